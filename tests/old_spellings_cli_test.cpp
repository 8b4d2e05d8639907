// Accumulation passes were called frames before shots existed, and scripts, jobs files,
// manifests and golden tests written then still say so. Each old spelling gives what the new
// one gives, bit for bit, says once that it is old, is hidden from --help, and given beside the
// new one is an error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/image_io.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;
namespace fs = std::filesystem;

namespace {

// The analytic sphere at 24², few samples: quick, and noisy enough that 2 passes differ from 1.
std::string ball() {
  std::string y = test::sphereScene("iso: [0.5]", "kind: gradient", 24, test::kTwoLayerComposite,
                                    "beauty.diffuse, beauty.specular", 4, 4);
  y.replace(y.find("path: o.exr"), 11, "path: ball.exr");
  return y;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(OldSpellingsCli, RenderFramesIsPassesBitForBitWithANote) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), ball());
  const std::string g = dir.file("ball.yaml");
  std::string out;
  ASSERT_EQ(test::runStrata("render " + g + " -o " + dir.file("new") + " --passes 2", &out), 0)
      << out;
  EXPECT_TRUE(has(out, ", 2 passes")) << out;
  EXPECT_FALSE(has(out, "note:")) << out;
  ASSERT_EQ(test::runStrata("render " + g + " -o " + dir.file("old") + " --frames 2", &out), 0)
      << out;
  EXPECT_TRUE(has(out,
                  "note: --frames is now --passes (progressive accumulation passes); "
                  "--frames still works"))
      << out;
  ASSERT_EQ(test::runStrata("render " + g + " -o " + dir.file("one"), &out), 0) << out;
  const io::Image now = io::readImage(dir.file("new/ball.exr"));
  const io::Image old = io::readImage(dir.file("old/ball.exr"));
  EXPECT_EQ(old.pixels, now.pixels);
  // An old flag read but dropped would render one pass: that image is another.
  EXPECT_NE(io::readImage(dir.file("one/ball.exr")).pixels, now.pixels);

  EXPECT_EQ(
      test::runStrata("render " + g + " -o " + dir.file("both") + " --passes 2 --frames 2", &out),
      1);
  EXPECT_TRUE(has(out,
                  "strata render: --frames and --passes are one option (--frames is its old "
                  "name): give --passes only"))
      << out;
  EXPECT_FALSE(fs::exists(dir.file("both")));
}

TEST(OldSpellingsCli, HelpShowsOnlyTheNewNames) {
  std::string out;
  for (const char* cmd : {"render", "reference"}) {
    ASSERT_EQ(test::runStrata(std::string(cmd) + " --help", &out), 0) << cmd;
    EXPECT_TRUE(has(out, "--passes")) << cmd << out;
    EXPECT_FALSE(has(out, "--frames")) << cmd << out;
  }
  ASSERT_EQ(test::runStrata("bench --help", &out), 0);
  EXPECT_TRUE(has(out, "--baseline-passes") && has(out, "--reference-passes")) << out;
  EXPECT_FALSE(has(out, "--baseline-frames") || has(out, "--reference-frames")) << out;
  EXPECT_TRUE(has(out, "--frames")) << out;  // the camera path's frames: a frame's meaning now
  // Built with the editor (without it, `edit --help` is the main help: no --script).
  if (test::runStrata("edit --help", &out) == 0 && has(out, "--script")) {
    EXPECT_TRUE(has(out, "--max-passes")) << out;
    EXPECT_FALSE(has(out, "--max-frames")) << out;
  }
}

TEST(OldSpellingsCli, ReferenceBenchAndEditTakeTheirOldFlags) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), ball());
  test::writeText(dir.file("bad.yaml"), "strata: 1\nname: bad\nnodes:\n  x: {type: Nope}\n");
  const std::string g = dir.file("ball.yaml");
  std::string out;
  ASSERT_EQ(test::runStrata("reference " + g + " -o " + dir.file("ref") +
                                " --size 16x16 --estimates 2 --frames 2",
                            &out),
            0)
      << out;
  EXPECT_TRUE(has(out, "note: --frames is now --passes")) << out;
  EXPECT_EQ(io::readImage(dir.file("ref/ball.exr")).attributes.at("strata:passes"), "2");
  EXPECT_TRUE(has(read(dir.file("ref/ball.stats.yaml")), "\n  passes: 2\n"));
  EXPECT_EQ(
      test::runStrata("reference " + g + " -o " + dir.file("r2") + " --passes 2 --frames 2", &out),
      1);
  EXPECT_TRUE(has(out, "give --passes only")) << out;

  // The note comes before the graph is even read; both names at once before anything runs.
  EXPECT_EQ(test::runStrata("bench " + dir.file("bad.yaml") + " --baseline-frames 4", &out), 1);
  EXPECT_TRUE(has(out, "note: --baseline-frames is now --baseline-passes")) << out;
  EXPECT_EQ(test::runStrata("bench " + g + " --reference-passes 8 --reference-frames 8", &out), 1);
  EXPECT_TRUE(has(out, "strata bench: --reference-frames and --reference-passes are one option"))
      << out;

  // Built without the editor, `edit --help` is the main help, which has no --script.
  if (test::runStrata("edit --help", &out) != 0 || !has(out, "--script")) return;
  // A window too small fails after the flags are checked, without opening anything.
  EXPECT_EQ(test::runStrata("edit --max-frames 2 --window 10x10", &out), 2);
  EXPECT_TRUE(has(out, "note: --max-frames is now --max-passes")) << out;
  EXPECT_EQ(test::runStrata("edit --max-passes 2 --max-frames 2", &out), 2);
  EXPECT_TRUE(has(out, "give --max-passes only")) << out;
}

TEST(OldSpellingsCli, AnOldJobsFileRendersTheSameAndItsOldManifestResumes) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), ball());
  const std::string jobs =
      "strata-jobs: 1\ngraphs: [ball.yaml]\nframes: 2\nvary:\n"
      "  surf.kd: [0.5, 0.8]\n";
  test::writeText(dir.file("old.yaml"), jobs);
  std::string now = jobs;
  replaceAll(now, "frames:", "passes:");
  test::writeText(dir.file("new.yaml"), now);
  std::string out;
  ASSERT_EQ(test::runStrata("batch " + dir.file("new.yaml"), &out), 0) << out;
  EXPECT_FALSE(has(out, "warning")) << out;
  ASSERT_EQ(test::runStrata("batch " + dir.file("old.yaml"), &out), 0) << out;
  EXPECT_TRUE(has(out, "old.yaml:3:1: warning: 'frames' is now 'passes'")) << out;
  EXPECT_TRUE(has(out, "2 rendered, 0 skipped")) << out;
  for (const char* kd : {"0.5", "0.8"}) {
    const std::string f = std::string("ball_kd-") + kd + ".exr";
    EXPECT_EQ(io::readImage(dir.file("old/" + f)).pixels,
              io::readImage(dir.file("new/" + f)).pixels)
        << f;
  }
  // The manifest as a batch wrote it before shots existed: `frames`, not `passes`.
  const std::string manifest = dir.file("old/old.batch/manifest.0-of-1.jsonl");
  std::string lines = read(manifest);
  ASSERT_TRUE(has(lines, "\"passes\":2,")) << lines;
  replaceAll(lines, "\"passes\":2,", "\"frames\":2,");
  test::writeText(manifest, lines);
  ASSERT_EQ(test::runStrata("batch " + dir.file("old.yaml"), &out), 0) << out;
  EXPECT_TRUE(has(out, "0 rendered, 2 skipped (up to date), 0 failed")) << out;
  ASSERT_EQ(test::runStrata("batch " + dir.file("old.yaml") + " --dry-run", &out), 0) << out;
  EXPECT_TRUE(has(out, "seed 1, passes 2")) << out;
  EXPECT_EQ(test::runStrata("batch " + dir.file("old.yaml") + " --status", &out), 0) << out;

  test::writeText(dir.file("both.yaml"), jobs + "passes: 2\n");
  EXPECT_EQ(test::runStrata("batch " + dir.file("both.yaml"), &out), 1);
  EXPECT_TRUE(has(out, "both.yaml:3:1: 'frames' is the old name of 'passes', which is given too"))
      << out;
}

TEST(OldSpellingsCli, AnOldGoldenTestReadsItsFramesAsPasses) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), ball());
  const std::string settings = dir.file("ball.golden.yaml");
  const std::string head = "strata_test: 1\nsize: 24x24\nestimates: 16\ntest_estimates: 2\n";
  const std::string tail = "seed: 7\nreference_seed: 1000\n";
  test::writeText(settings, head + "passes: 2\n" + tail);
  std::string out;
  ASSERT_EQ(test::runStrata("test " + settings + " --update -o " + dir.file("o"), &out), 0) << out;
  EXPECT_TRUE(has(out, "16 estimates x 2 passes")) << out;
  const std::string stats = dir.file("ball/ball.stats.yaml");
  EXPECT_TRUE(has(read(stats), "\n  passes: 2\n")) << read(stats);

  // `frames: 2` is read as 2 passes: at the default of 1 the reference would not match.
  test::writeText(settings, head + "frames: 2\n" + tail);
  ASSERT_EQ(test::runStrata("test " + settings + " -o " + dir.file("o"), &out), 0) << out;
  EXPECT_TRUE(has(out, "PASS  ball")) << out;
  EXPECT_TRUE(has(out,
                  "ball.golden.yaml:5:1: note: 'frames' is now 'passes' (progressive "
                  "accumulation passes per estimate); 'frames' still works"))
      << out;

  // A reference written before shots says `frames` in its info: still read, and checked.
  std::string s = read(stats);
  replaceAll(s, "\n  passes: 2\n", "\n  frames: 2\n");
  test::writeText(stats, s);
  ASSERT_EQ(test::runStrata("test " + settings + " -o " + dir.file("o"), &out), 0) << out;
  test::writeText(settings, head + "passes: 1\n" + tail);
  EXPECT_EQ(test::runStrata("test " + settings + " -o " + dir.file("o"), &out), 1) << out;
  EXPECT_TRUE(has(out, "the reference averages 2 passes per estimate, the settings say 1")) << out;

  test::writeText(settings, head + "passes: 2\nframes: 2\n" + tail);
  EXPECT_EQ(test::runStrata("test " + settings + " -o " + dir.file("o"), &out), 1) << out;
  EXPECT_TRUE(has(out,
                  "ball.golden.yaml:6:1: 'frames' is the old name of 'passes', which is "
                  "given too: keep 'passes'"))
      << out;
}
