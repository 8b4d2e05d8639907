// strata batch on a real single-node Slurm (scripts/slurm-local.sh; packages from
// scripts/setup.sh): an array of 3 tasks over 6 items, one task cancelled while it renders
// (found through its manifest's "started" line), then both ways of recovering — only the missing
// index, and the whole array — with every output there once, complete, and nothing rendered
// twice. Release suite only (label release_only): it runs daemons and takes a minute.
// GCC 12 at -O1 (the sanitizer build) warns falsely that <regex>'s std::function members may
// be used uninitialized; the pragma must come before the first header that brings them in.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include "io/image_io.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;
namespace fs = std::filesystem;

namespace {

int sh(const std::string& cmd, std::string* out = nullptr) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::string text;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, n);
  const int status = pclose(p);
  if (out) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string field(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":\"";
  const auto at = line.find(k);
  if (at == std::string::npos) return "";
  return line.substr(at + k.size(), line.find('"', at + k.size()) - at - k.size());
}

struct Line {
  std::string event, item, shard, slurm;
};

std::vector<Line> manifest(const fs::path& batchDir) {
  std::vector<Line> lines;
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(batchDir, ec)) {
    if (f.path().extension() != ".jsonl") continue;
    std::ifstream in(f.path());
    std::string l;
    while (std::getline(in, l))
      lines.push_back({field(l, "event"), field(l, "item"), field(l, "shard"), field(l, "slurm")});
  }
  return lines;
}

int count(const std::vector<Line>& lines, const std::string& event, const std::string& item) {
  int n = 0;
  for (const auto& l : lines) n += l.event == event && l.item == item;
  return n;
}

class BatchSlurm : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string out;
    const std::string script = STRATA_SOURCE_DIR "/scripts/slurm-local.sh";
    ASSERT_EQ(sh("bash " + script + " start " + cluster_.path().string(), &out), 0)
        << out << "(the packages come from scripts/setup.sh)";
    std::smatch m;
    ASSERT_TRUE(std::regex_search(out, m, std::regex("export SLURM_CONF=(\\S+)"))) << out;
    setenv("SLURM_CONF", m[1].str().c_str(), 1);
    started_ = true;
  }
  void TearDown() override {
    if (!started_) return;
    // Nothing of ours outlives the test: cancel what is left, then stop the daemons.
    sh("scancel --quiet --user=$(id -un)");
    for (int i = 0; i < 100 && !queueEmpty(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    sh("bash " STRATA_SOURCE_DIR "/scripts/slurm-local.sh stop " + cluster_.path().string());
  }
  static bool queueEmpty(const std::string& job = "") {
    std::string out;
    const int rc = sh("squeue -h" + (job.empty() ? std::string() : " -j " + job) + " -o %i", &out);
    return (rc == 0 && out.find_first_not_of(" \n") == std::string::npos) ||
           out.find("Invalid job id") != std::string::npos;
  }
  static void waitFor(const std::string& job) {
    for (int i = 0; i < 1200 && !queueEmpty(job); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    ASSERT_TRUE(queueEmpty(job)) << "job " << job << " did not finish in 5 minutes";
  }

  test::TempDir cluster_;
  bool started_ = false;
};

}  // namespace

TEST_F(BatchSlurm, ACancelledTaskIsRecoveredByResubmittingWithoutRenderingAnythingTwice) {
  test::TempDir dir;
  std::string g = test::sphereScene("iso: [0.5]", "kind: gradient", 32, test::kTwoLayerComposite,
                                    "beauty.diffuse, beauty.specular", 32, 32);
  g.replace(g.find("path: o.exr"), 11, "path: ball.exr, png: ball.png");
  test::writeText(dir.file("ball.yaml"), g);
  // 6 items over 3 tasks; each item a few seconds of accumulation passes, long enough for the
  // cancel to land in the middle of one.
  test::writeText(dir.file("farm.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\npasses: 600\nvary:\n"
                  "  surf.kd: [0.3, 0.4, 0.5, 0.6, 0.7, 0.8]\n");
  const std::string jobs = dir.file("farm.yaml");
  const fs::path out = dir.path() / "farm", batchDir = out / "farm.batch";
  std::string text;
  ASSERT_EQ(
      test::runStrata(
          "batch " + jobs + " --slurm --tasks 3 --no-wait --sbatch \"--time=30 --comment=strata\"",
          &text),
      0)
      << text;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("submitted job (\\d+): array 0-2 of 3 tasks")))
      << text;
  const std::string job = m[1];

  // Task 1 renders items 2 and 3; cancel it once its first item has started.
  std::string victim, task;
  for (int i = 0; i < 2400 && victim.empty(); ++i) {
    for (const auto& l : manifest(batchDir))
      if (l.event == "started" && l.shard == "1/3") victim = l.item, task = l.slurm;
    if (victim.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(victim, "ball_kd-0.5") << "task 1 never started an item";
  ASSERT_EQ(task, job + "_1");
  ASSERT_EQ(sh("scancel " + task, &text), 0) << text;
  waitFor(job);
  auto lines = manifest(batchDir);
  ASSERT_EQ(count(lines, "done", victim), 0)
      << "the item finished before the cancel: make it longer";
  for (const char* item : {"ball_kd-0.3", "ball_kd-0.4", "ball_kd-0.7", "ball_kd-0.8"})
    EXPECT_EQ(count(lines, "done", item), 1) << item;
  EXPECT_EQ(count(lines, "started", "ball_kd-0.6"), 0);
  EXPECT_FALSE(fs::exists(out / "ball_kd-0.5.exr"));
  EXPECT_EQ(test::runStrata("batch " + jobs + " --status", &text), 1) << text;
  EXPECT_NE(text.find("ball_kd-0.5: started"), std::string::npos) << text;
  EXPECT_NE(text.find("(slurm " + task + "), no end yet"), std::string::npos) << text;
  EXPECT_NE(text.find("shards with work left (of 3): 1\n"), std::string::npos) << text;

  // Recovery 1: only the missing index, still shard 1 of 3 (N is in the script, not Slurm's).
  ASSERT_EQ(test::runStrata("batch " + jobs + " --slurm --missing", &text), 0) << text;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("submitted job (\\d+): array 1 of 3 tasks")))
      << text;
  const std::string again = m[1];
  EXPECT_NE(text.find("6 items: 6 done"), std::string::npos) << text;
  lines = manifest(batchDir);
  for (const auto& l : lines)
    if (l.slurm == again + "_1") {
      EXPECT_EQ(l.shard, "1/3") << l.item;
    }
  // Recovery 2: the whole array again, which finds nothing left to do.
  ASSERT_EQ(test::runStrata("batch " + jobs + " --slurm --tasks 3", &text), 0) << text;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("submitted job (\\d+): array 0-2 of 3 tasks")))
      << text;
  const std::string whole = m[1];
  for (int k = 0; k < 3; ++k) {
    std::ifstream log(batchDir / ("slurm-" + whole + "_" + std::to_string(k) + ".out"));
    const std::string t((std::istreambuf_iterator<char>(log)), {});
    EXPECT_NE(
        t.find("0 rendered, 2 skipped (up to date), 0 failed; shard " + std::to_string(k) + "/3"),
        std::string::npos)
        << t;
  }

  // Every item rendered exactly once in all: the four of the first job were not rendered again.
  lines = manifest(batchDir);
  for (const char* kd : {"0.3", "0.4", "0.5", "0.6", "0.7", "0.8"}) {
    const std::string item = std::string("ball_kd-") + kd;
    EXPECT_EQ(count(lines, "done", item), 1) << item;
    EXPECT_EQ(count(lines, "started", item), item == victim ? 2 : 1) << item;
  }
  // Every output once and whole (it reads back at full size), and nothing else beside them.
  std::set<std::string> files;
  for (const auto& f : fs::directory_iterator(out))
    if (!f.is_directory()) files.insert(f.path().filename().string());
  std::set<std::string> expected;
  for (const char* kd : {"0.3", "0.4", "0.5", "0.6", "0.7", "0.8"})
    for (const char* ext : {".exr", ".png"}) expected.insert(std::string("ball_kd-") + kd + ext);
  EXPECT_EQ(files, expected);
  for (const auto& f : expected) {
    const io::Image img = io::readImage((out / f).string());
    EXPECT_EQ(img.width, 32) << f;
    EXPECT_EQ(img.height, 32) << f;
    if (f.size() > 4 && f.substr(f.size() - 4) == ".exr") {
      EXPECT_GE(img.channelIndex("specular.B"), 0) << f;
    }
  }
}
