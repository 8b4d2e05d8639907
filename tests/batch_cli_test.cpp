// strata batch as a user runs it: sweeps that reuse the cache, resume, shards that agree,
// failures that do not stop the rest, kills that leave nothing half-written, bad jobs files
// refused before anything renders, and the Slurm script.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "io/image_io.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;
namespace fs = std::filesystem;

namespace {

// The analytic sphere, 16², transparent background: the composite is exactly
// diffuse + gain·specular, which the tests check pixel by pixel.
std::string sphere(int samples = 4) {
  std::string y = test::sphereScene("iso: [0.5]", "kind: gradient", 16, test::kTwoLayerComposite,
                                    "beauty.diffuse, beauty.specular", samples, samples);
  y.replace(y.find("path: o.exr"), 11, "path: ball.exr, png: ball.png");
  return y;
}

const char* kSweep =
    "strata-jobs: 1\n"
    "graphs: [ball.yaml]\n"
    "passes: 2\n"
    "vary:\n"
    "  surf.kd: [0.5, 0.8]\n"
    "  comp.layers[beauty.specular].gain: [0, 0.5, 1]\n";

// One line of a manifest, as the test reads it (not through the code under test): the value of
// a top-level string field, and whether node `id` ran.
std::string field(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":\"";
  const auto at = line.find(k);
  if (at == std::string::npos) return "";
  return line.substr(at + k.size(), line.find('"', at + k.size()) - at - k.size());
}
bool ran(const std::string& line, const std::string& id) {
  const auto at = line.find("{\"id\":\"" + id + "\"");
  return at != std::string::npos &&
         line.compare(line.find("\"executed\":", at), 15, "\"executed\":true") == 0;
}

std::vector<std::string> manifestLines(const fs::path& batchDir, const std::string& event = "") {
  std::vector<std::string> lines;
  for (const auto& f : fs::directory_iterator(batchDir)) {
    if (f.path().extension() != ".jsonl") continue;
    std::ifstream in(f.path());
    std::string l;
    while (std::getline(in, l))
      if (event.empty() || field(l, "event") == event) lines.push_back(l);
  }
  return lines;
}

float channel(const io::Image& img, const std::string& name, int x, int y) {
  const int c = img.channelIndex(name);
  EXPECT_GE(c, 0) << name;
  return c < 0 ? 0 : img.at(x, y, c);
}

// The composite of each pixel against diffuse + gain·specular (half precision in the EXR).
void expectComposite(const std::string& exr, double gain) {
  const io::Image img = io::readImage(exr);
  int covered = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (channel(img, "A", x, y) <= 0) continue;
      ++covered;
      const float d = channel(img, "diffuse.R", x, y), s = channel(img, "specular.R", x, y);
      EXPECT_NEAR(channel(img, "R", x, y), d + gain * s, 2e-3 * (1 + d + s)) << exr;
    }
  EXPECT_GT(covered, 20) << exr;
}

}  // namespace

TEST(BatchCli, ASweepReusesTheCacheAndResumes) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), sphere());
  test::writeText(dir.file("sweep.yaml"), kSweep);
  std::string out;
  ASSERT_EQ(test::runStrata("batch " + dir.file("sweep.yaml"), &out), 0) << out;
  EXPECT_NE(out.find("6 rendered, 0 skipped (up to date), 0 failed"), std::string::npos) << out;
  const fs::path o = dir.path() / "sweep";  // a folder named after the jobs file
  for (const char* kd : {"0.5", "0.8"})
    for (const auto& [gain, g] : std::map<std::string, double>{{"0", 0}, {"0.5", 0.5}, {"1", 1}}) {
      const std::string stem = std::string("ball_kd-") + kd + "_gain-" + gain;
      EXPECT_TRUE(fs::exists(o / (stem + ".png"))) << stem;
      expectComposite((o / (stem + ".exr")).string(), g);
      EXPECT_TRUE(fs::exists(o / "sweep.batch" / "logs" / (stem + ".log"))) << stem;
    }
  // The passes ran once per kd; the gains only re-ran the composite and the output.
  const auto done = manifestLines(o / "sweep.batch", "done");
  ASSERT_EQ(done.size(), 6u);
  int traced = 0;
  for (const auto& l : done) {
    traced += ran(l, "beauty");
    EXPECT_TRUE(ran(l, "comp") && ran(l, "out")) << l;
    // The first gain of each kd traces; the rest reuse its passes.
    const std::string item = field(l, "item");
    EXPECT_EQ(ran(l, "beauty"), item.size() > 7 && item.substr(item.size() - 7) == "_gain-0") << l;
  }
  EXPECT_EQ(traced, 2);
  for (const auto& l : done)
    for (const char* k : {"\"inputs\":", "\"seed\":1", "\"passes\":2", "\"samples\":", "\"host\":",
                          "\"outputs\":[{\"path\":\"ball_", "\"build\":\"0."})
      EXPECT_NE(l.find(k), std::string::npos) << k << " in " << l;

  // Again: nothing to do, nothing touched.
  const auto mtime = fs::last_write_time(o / "ball_kd-0.5_gain-0.exr");
  ASSERT_EQ(test::runStrata("batch " + dir.file("sweep.yaml"), &out), 0) << out;
  EXPECT_NE(out.find("0 rendered, 6 skipped (up to date), 0 failed"), std::string::npos) << out;
  EXPECT_EQ(fs::last_write_time(o / "ball_kd-0.5_gain-0.exr"), mtime);
  // A new sweep value renders its own items only; the others keep their names and files.
  std::string more = kSweep;
  more.replace(more.find("[0, 0.5, 1]"), 11, "[0, 0.25, 0.5, 1]");
  test::writeText(dir.file("sweep.yaml"), more);
  ASSERT_EQ(test::runStrata("batch " + dir.file("sweep.yaml"), &out), 0) << out;
  EXPECT_NE(out.find("2 rendered, 6 skipped (up to date), 0 failed"), std::string::npos) << out;
  expectComposite((o / "ball_kd-0.8_gain-0.25.exr").string(), 0.25);
  // The graph changed (more samples): everything is out of date; --force renders regardless.
  test::writeText(dir.file("ball.yaml"), sphere(5));
  ASSERT_EQ(test::runStrata("batch " + dir.file("sweep.yaml") + " --shard 0/2", &out), 0) << out;
  EXPECT_NE(out.find("4 rendered, 0 skipped"), std::string::npos) << out;
  ASSERT_EQ(test::runStrata("batch " + dir.file("sweep.yaml") + " --force --shard 0/2", &out), 0);
  EXPECT_NE(out.find("4 rendered, 0 skipped"), std::string::npos) << out;
  EXPECT_EQ(test::runStrata("batch " + dir.file("sweep.yaml") + " --status", &out), 1) << out;
  EXPECT_NE(out.find("8 items: 4 done, 0 failed, 0 started without an end, 0 never rendered, 4 "
                     "out of date"),
            std::string::npos)
      << out;
}

TEST(BatchCli, AnItemRendersTheSameInWhicheverShard) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), sphere());
  test::writeText(dir.file("j.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\nseed: per-item\nturntable: {views: 4, "
                  "degrees: 90}\n");
  std::string out;
  ASSERT_EQ(test::runStrata("batch " + dir.file("j.yaml") + " -o " + dir.file("one"), &out), 0)
      << out;
  for (const char* s : {"1/2", "0/2"})
    ASSERT_EQ(test::runStrata(
                  "batch " + dir.file("j.yaml") + " -o " + dir.file("two") + " --shard " + s, &out),
              0)
        << out;
  std::set<std::string> seeds;
  for (int v = 0; v < 4; ++v) {
    const std::string name = "ball_000" + std::to_string(v) + ".exr";
    const io::Image a = io::readImage(dir.file("one/" + name));
    const io::Image b = io::readImage(dir.file("two/" + name));
    EXPECT_EQ(a.pixels, b.pixels) << name;
    seeds.insert(a.attributes.at("strata:seed"));
  }
  EXPECT_EQ(seeds.size(), 4u);  // per-item seeds: each view its own noise
  // A gain sweep, split so that an item reusing its neighbour's passes in one run starts fresh
  // in the other: the same pixels either way (an estimate depends on seed and pass count only).
  test::writeText(dir.file("g.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\npasses: 3\nvary: {comp.layers.1.gain: [0, "
                  "0.5, 1, 2]}\n");
  ASSERT_EQ(test::runStrata("batch " + dir.file("g.yaml") + " -o " + dir.file("one"), &out), 0);
  for (const char* s : {"0/2", "1/2"})
    ASSERT_EQ(test::runStrata(
                  "batch " + dir.file("g.yaml") + " -o " + dir.file("two") + " --shard " + s, &out),
              0)
        << out;
  for (const char* gain : {"0", "0.5", "1", "2"}) {
    const std::string name = std::string("ball_gain-") + gain + ".exr";
    EXPECT_EQ(io::readImage(dir.file("one/" + name)).pixels,
              io::readImage(dir.file("two/" + name)).pixels)
        << name;
  }
  // The turntable turned the camera by 90/4 degrees a view, from the graph's 30.
  const auto done = manifestLines(dir.path() / "two" / "j.batch", "done");
  ASSERT_EQ(done.size(), 4u);
  std::set<std::string> azimuths;
  for (const auto& l : done) azimuths.insert(l.substr(l.find("cam.azimuth=") + 12, 5));
  EXPECT_EQ(azimuths, (std::set<std::string>{"30\"],", "52.5\"", "75\"],", "97.5\""}));
}

TEST(BatchCli, AFailingItemIsReportedAndTheOthersGoOn) {
  test::TempDir dir;
  std::string good(8 * 8 * 8, '\0');
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x)
        good[(z * 8 + y) * 8 + x] = char(std::hypot(x - 3.5, y - 3.5, z - 3.5) < 3 ? 200 : 0);
  test::writeText(dir.file("good.raw"), good);
  test::writeText(dir.file("short.raw"), good.substr(0, 100));  // a cut-off copy
  std::string g = sphere();
  g.replace(g.find("procedural: sphere, dims: [64, 64, 64]"), 38,
            "path: good.raw, dims: [8, 8, 8]");
  test::writeText(dir.file("ball.yaml"), g);
  test::writeText(dir.file("j.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\nvary:\n  vol.path: [good.raw, short.raw]\n"
                  "  comp.layers.1.gain: [0, 1]\n");
  std::string out;
  EXPECT_EQ(test::runStrata("batch " + dir.file("j.yaml"), &out), 1) << out;
  EXPECT_NE(out.find("2 rendered, 0 skipped (up to date), 2 failed"), std::string::npos) << out;
  EXPECT_NE(out.find("ball_path-short.raw_gain-0: FAILED"), std::string::npos) << out;
  const fs::path o = dir.path() / "j";
  EXPECT_TRUE(fs::exists(o / "ball_path-good.raw_gain-1.exr"));
  EXPECT_FALSE(fs::exists(o / "ball_path-short.raw_gain-0.exr"));
  EXPECT_EQ(manifestLines(o / "j.batch", "failed").size(), 2u);
  std::ifstream log(o / "j.batch" / "logs" / "ball_path-short.raw_gain-1.log");
  const std::string text((std::istreambuf_iterator<char>(log)), {});
  EXPECT_NE(text.find("FAILED"), std::string::npos) << text;
  // Again: the failed ones are tried again, the rendered ones are not.
  EXPECT_EQ(test::runStrata("batch " + dir.file("j.yaml"), &out), 1) << out;
  EXPECT_NE(out.find("0 rendered, 2 skipped (up to date), 2 failed"), std::string::npos) << out;
}

TEST(BatchCli, BadJobsFilesAreRefusedBeforeAnythingRenders) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), sphere());
  test::writeText(dir.file("copy.yaml"), sphere());
  struct Case {
    std::string jobs, args, expected;
  };
  const std::string head = "strata-jobs: 1\ngraphs: [ball.yaml]\n";
  const std::vector<Case> cases = {
      // A near miss of the old name suggests the name now.
      {head + "frame: 4\n", "",
       "j.yaml:3:1: unknown key 'frame' in the jobs file — did you mean "
       "'passes'?"},
      {head + "vary:\n  surf.kdd: [0.5, 0.6]\n", "",
       "j.yaml:4:3: 'surf.kdd' in ball.yaml: Surfaces has no parameter 'kdd' — did you mean 'kd'?"},
      {head + "vary:\n  comp.layers[sss].gain: [1]\n", "",
       "j.yaml:4:3: 'comp.layers[sss].gain' in ball.yaml: no link of comp.layers comes from 'sss'"},
      {head + "vary:\n  surf.kd: []\n", "", "product of the sweeps is empty"},
      {head + "set: {out.path: same.exr}\nvary:\n  surf.kd: [0.5, 0.6]\n", "",
       ""},  // fine: the sweep's suffix keeps the files apart
      {"strata-jobs: 1\ngraphs: [ball.yaml, copy.yaml]\n", "",
       "items 'ball' and 'copy' both write " + dir.file("j/ball.exr") +
           ": every item needs its own files (give one graph entry a 'name:'"},
      {"strata-jobs: 1\ngraphs: [ball.yaml, {path: ball.yaml, name: again, set: {surf.kd: 1}}]\n",
       "", ""},  // fine: the named entry writes to j/again/
      {head + "vary:\n  surf.kd: [0.5]\n", "--shard 3/2", "--shard 3/2: K must be from 0 to 1"},
      {"strata-jobs: 1\ngraphs: [nothere.yaml]\n", "", "cannot open graph file"},
      {head + "set: {comp.layers[beauty.specular].gain: 1}\n", "", "needs quotes"},
  };
  for (const auto& c : cases) {
    test::writeText(dir.file("j.yaml"), c.jobs);
    std::string out;
    const int rc = test::runStrata("batch " + dir.file("j.yaml") + " " + c.args, &out);
    if (c.expected.empty()) {
      EXPECT_EQ(rc, 0) << c.jobs << out;
      if (c.jobs.find("name: again") != std::string::npos) {
        EXPECT_TRUE(fs::exists(dir.file("j/ball.exr"))) << out;
        EXPECT_TRUE(fs::exists(dir.file("j/again/ball.exr"))) << out;
      }
      fs::remove_all(dir.file("j"));
      continue;
    }
    EXPECT_EQ(rc, 1) << c.jobs << out;
    EXPECT_NE(out.find(c.expected), std::string::npos) << c.jobs << "---\n" << out;
    EXPECT_FALSE(fs::exists(dir.file("j"))) << c.jobs << out;  // nothing written, not even a folder
  }
}

TEST(BatchCli, AKilledRunLeavesNoPartialFileAndTheNextRunFinishesIt) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), sphere(64));
  // Slow items (accumulation passes at 64 samples), so the kill lands in the middle of one.
  test::writeText(dir.file("j.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\nsize: 48x48\npasses: 400\nvary:\n"
                  "  surf.kd: [0.5, 0.6]\n");
  const fs::path o = dir.path() / "j";
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stdout)) _exit(126);
    execl(STRATA_BINARY, STRATA_BINARY, "batch", dir.file("j.yaml").c_str(), nullptr);
    _exit(127);
  }
  // Wait for the first item's "started" line, then kill the process in the middle of it.
  bool started = false;
  for (int i = 0; i < 600 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (fs::exists(o / "j.batch")) started = !manifestLines(o / "j.batch", "started").empty();
  }
  ASSERT_TRUE(started);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(manifestLines(o / "j.batch", "done").empty()) << "the item ended before the kill";
  for (const auto& f : fs::directory_iterator(o))
    EXPECT_TRUE(f.is_directory()) << f.path();  // no output, whole or partial
  // What a writer killed in the middle of its file would leave: its temporary, older than the
  // next run's start.
  test::writeText((o / ".ball_kd-0.6.tmp-4242-0.exr").string(), "half an EXR");
  fs::last_write_time(o / ".ball_kd-0.6.tmp-4242-0.exr",
                      fs::file_time_type::clock::now() - std::chrono::minutes(5));
  std::string out;
  EXPECT_EQ(test::runStrata("batch " + dir.file("j.yaml") + " --status", &out), 1);
  EXPECT_NE(out.find("ball_kd-0.5: started"), std::string::npos) << out;
  // Fewer passes now, so the finishing run is quick; the killed temporary goes with it.
  test::writeText(dir.file("j.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\nsize: 48x48\npasses: 2\nvary:\n"
                  "  surf.kd: [0.5, 0.6]\n");
  ASSERT_EQ(test::runStrata("batch " + dir.file("j.yaml"), &out), 0) << out;
  EXPECT_NE(out.find("2 rendered"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(o / ".ball_kd-0.6.tmp-4242-0.exr"));
  std::ifstream log(o / "j.batch" / "logs" / "ball_kd-0.6.log");
  const std::string text((std::istreambuf_iterator<char>(log)), {});
  EXPECT_NE(text.find("removed a killed run's temporary file"), std::string::npos) << text;
  EXPECT_EQ(test::runStrata("batch " + dir.file("j.yaml") + " --status", &out), 0) << out;
}

TEST(BatchCli, DryRunListsItemsAndTheArrayScript) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), sphere());
  test::writeText(dir.file("j.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\nvary:\n  surf.kd: [0.5, 0.6, 0.7, 0.8]\n");
  std::string out;
  ASSERT_EQ(test::runStrata("batch " + dir.file("j.yaml") + " --dry-run --shard 1/2", &out), 0);
  EXPECT_NE(out.find("shard 1/2: items 2..3"), std::string::npos) << out;
  EXPECT_NE(out.find("[2] ball_kd-0.7: render (never rendered)"), std::string::npos) << out;
  EXPECT_NE(out.find("    set surf.kd=0.7"), std::string::npos) << out;
  EXPECT_NE(out.find("    -> ball_kd-0.7.exr"), std::string::npos) << out;
  EXPECT_EQ(out.find("ball_kd-0.5"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir.file("j")));
  ASSERT_EQ(test::runStrata("batch " + dir.file("j.yaml") +
                                " --dry-run --slurm --tasks 3 --sbatch \"--gres=gpu:1 -p 'gpu q'\"",
                            &out),
            0)
      << out;
  for (const char* want : {"#!/bin/sh\n", "#SBATCH --array=0-2\n", "#SBATCH --job-name=strata-j\n",
                           "--shard \"${SLURM_ARRAY_TASK_ID}/3\"", "slurm-%A_%a.out",
                           "sbatch' '--parsable' "
                           "'--gres=gpu:1' '-p' 'gpu q'"})
    EXPECT_NE(out.find(want), std::string::npos) << want << "\n" << out;
  EXPECT_FALSE(fs::exists(dir.file("j")));
  // After shard 1 of 3 is done, --missing submits only indices 0 and 2.
  ASSERT_EQ(test::runStrata("batch " + dir.file("j.yaml") + " --shard 1/3", &out), 0) << out;
  ASSERT_EQ(test::runStrata("batch " + dir.file("j.yaml") + " --dry-run --slurm --missing", &out),
            0)
      << out;
  EXPECT_NE(out.find("#SBATCH --array=0,2\n"), std::string::npos) << out;
  EXPECT_NE(out.find("/3\""), std::string::npos) << out;  // N from the manifests: still 3
  EXPECT_EQ(test::runStrata("batch " + dir.file("j.yaml") + " --status", &out), 1) << out;
  EXPECT_NE(out.find("shards with work left (of 3): 0,2"), std::string::npos) << out;
  EXPECT_EQ(test::runStrata("batch " + dir.file("j.yaml") + " --tasks 2", &out), 1);
  EXPECT_NE(out.find("go with --slurm"), std::string::npos) << out;
}

TEST(BatchCli, SetReachesALayerFromTheCommandLine) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), sphere());
  std::string out;
  ASSERT_EQ(test::runStrata("render " + dir.file("ball.yaml") + " -o " + dir.file("a") +
                                " --set comp.layers.1.gain=0",
                            &out),
            0)
      << out;
  expectComposite(dir.file("a/ball.exr"), 0);
  ASSERT_EQ(test::runStrata("render " + dir.file("ball.yaml") + " -o " + dir.file("b") +
                                " --set 'comp.layers[beauty.specular].gain=2'",
                            &out),
            0)
      << out;
  expectComposite(dir.file("b/ball.exr"), 2);
  EXPECT_EQ(test::runStrata(
                "render " + dir.file("ball.yaml") + " --set 'comp.layers[beauty].gain=2'", &out),
            1);
  EXPECT_NE(out.find("'beauty' feeds 2 links of comp.layers: 0 (beauty.diffuse), 1 "
                     "(beauty.specular)"),
            std::string::npos)
      << out;
}
