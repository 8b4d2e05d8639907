// Accumulation passes were called frames before shots existed. Jobs files and manifests written
// then still say `frames`: they read as `passes` do, with a warning at the line, and a file
// that says both is refused. Without GL.
#include <gtest/gtest.h>

#include "batch/items.h"
#include "batch/jobs_file.h"
#include "batch/manifest.h"
#include "batch/resume.h"
#include "support/test_support.h"

using namespace strata;
using namespace strata::batch;

namespace {

struct Parsed {
  std::vector<Item> items;
  std::vector<std::string> warnings;  // formatted as the user sees them
  std::string errors;
};

Parsed parse(const std::string& text) {
  Parsed p;
  Diagnostics d;
  const JobsFile j = parseJobs(text, "jobs.yaml", d);
  if (d.ok()) p.items = expandJobs(j, d);
  for (const auto& w : j.warnings) p.warnings.push_back(w.format());
  p.errors = d.str();
  return p;
}

// Everything an item renders from, as one line: an old spelling must change none of it.
std::string describe(const Item& it) {
  std::string s = it.name + " | " + it.suffix + " | seed " + std::to_string(it.seed) +
                  " | passes " + std::to_string(it.passes) + " | size " + it.size;
  for (const auto& x : it.sets) s += " | " + x.target + "=" + x.value.yaml;
  return s;
}

std::vector<std::string> describe(const std::vector<Item>& items) {
  std::vector<std::string> out;
  for (const auto& it : items) out.push_back(describe(it));
  return out;
}

}  // namespace

TEST(OldSpellings, TopLevelFramesIsPassesWithAWarningAtItsLine) {
  const std::string head = "strata-jobs: 1\ngraphs: [h.yaml]\n";
  const std::string tail = "vary: {surf.kd: [0.5, 0.7]}\nturntable: 3\n";
  const Parsed now = parse(head + "passes: 6\n" + tail);
  const Parsed old = parse(head + "frames: 6\n" + tail);
  ASSERT_EQ(now.errors, "");
  ASSERT_EQ(old.errors, "");
  ASSERT_EQ(now.items.size(), 6u);
  EXPECT_EQ(describe(old.items), describe(now.items));
  EXPECT_EQ(old.items[0].passes, 6);  // read, not left at the default of 1
  EXPECT_TRUE(now.warnings.empty());
  ASSERT_EQ(old.warnings.size(), 1u);
  EXPECT_EQ(old.warnings[0],
            "jobs.yaml:3:1: warning: 'frames' is now 'passes' (progressive accumulation passes "
            "per item); 'frames' still works");
}

TEST(OldSpellings, AFramesSweepIsThePassesSweepWithAWarningAtItsKey) {
  const std::string head = "strata-jobs: 1\ngraphs: [h.yaml]\nseed: per-item\nvary:\n";
  const Parsed now = parse(head + "  surf.kd: [0.5]\n  passes: [2, 8]\n");
  const Parsed old = parse(head + "  surf.kd: [0.5]\n  frames: [2, 8]\n");
  ASSERT_EQ(now.errors, "");
  ASSERT_EQ(old.errors, "");
  // The same names (so the same files), seeds and passes: the sweep is keyed `passes`.
  EXPECT_EQ(describe(old.items), describe(now.items));
  ASSERT_EQ(old.items.size(), 2u);
  EXPECT_EQ(old.items[1].name, "h_kd-0.5_passes-8");
  EXPECT_EQ(old.items[1].passes, 8);
  ASSERT_EQ(old.warnings.size(), 1u);
  EXPECT_EQ(old.warnings[0],
            "jobs.yaml:6:3: warning: 'frames' in 'vary' is now 'passes' (progressive "
            "accumulation passes per item, and its items' names say passes); 'frames' still "
            "works");
}

TEST(OldSpellings, BothNamesAtOnceAreAnError) {
  const std::string head = "strata-jobs: 1\ngraphs: [h.yaml]\n";
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {head + "passes: 2\nframes: 2\n",
       "jobs.yaml:4:1: 'frames' is the old name of 'passes', which is given too: keep 'passes'"},
      {head + "frames: 2\npasses: 2\n",
       "jobs.yaml:3:1: 'frames' is the old name of 'passes', which is given too: keep 'passes'"},
      {head + "vary:\n  passes: [1, 2]\n  frames: [4]\n",
       "jobs.yaml:5:3: 'frames' is the old name of 'passes', which is given too in 'vary': keep "
       "'passes'"},
      // Fixed under the old name and varied under the new one is still both.
      {head + "frames: 2\nvary: {passes: [1, 2]}\n",
       "jobs.yaml:4:8: 'passes' is both set and varied: keep one"},
      {head + "vary: {passes: [0]}\n",
       "jobs.yaml:3:17: 'passes' (progressive accumulation passes per item) expects an integer "
       "1..100000000, got '0'"},
      {head + "set: {frames: 2}\n",
       "jobs.yaml:3:7: 'frames' is not node.param: 'frames' is a top-level key of the jobs file"},
  };
  for (const auto& c : cases) {
    const Parsed p = parse(c.text);
    EXPECT_NE(p.errors.find(c.expected), std::string::npos) << c.text << "---\n" << p.errors;
  }
}

TEST(OldSpellings, AManifestLineThatSaysFramesStillResumes) {
  test::TempDir dir;
  test::writeText(dir.file("a.exr"), "pixels");
  Entry e;
  e.event = "done";
  e.item = "a";
  e.key = "K";
  e.seed = 3;
  e.passes = 8;
  e.outputs = {recordOf(dir.file("a.exr"), dir.path().string())};
  std::string line = toJsonLine(e);
  const size_t at = line.find("\"passes\":8");
  ASSERT_NE(at, std::string::npos) << line;
  line.replace(at, 10, "\"frames\":8");  // as a batch wrote it before shots existed
  Entry back;
  ASSERT_TRUE(parseJsonLine(line, back)) << line;
  EXPECT_EQ(back.passes, 8);
  EXPECT_EQ(back.seed, 3u);
  EXPECT_TRUE(decide("a", "K", {back}, dir.path().string()).upToDate);
}
