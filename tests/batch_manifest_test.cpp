// Manifests, resume decisions, content hashes and stale temporaries, without GL.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "batch/content_hash.h"
#include "batch/manifest.h"
#include "batch/resume.h"
#include "batch/stale_temps.h"
#include "support/test_support.h"

using namespace strata;
using namespace strata::batch;
namespace fs = std::filesystem;

namespace {

Entry doneEntry(const std::string& item, const std::string& key) {
  Entry e;
  e.event = "done";
  e.item = item;
  e.index = 4;
  e.shard = "1/3";
  e.host = "node7";
  e.pid = 4242;
  e.slurm = "17_1";
  e.time = "2024-05-01T10:00:00Z";
  e.key = key;
  e.build = "0.1.0+gabc";
  e.graph = "g/head.yaml";
  e.graphHash = "0123456789abcdef";
  e.inputs = {{"/data/ct \"head\".raw", "aaaa"}, {"sky.exr", "bbbb"}};
  e.overrides = {"comp.layers[beauty.specular].gain=[1, 0.5, 0.5]", "note=a\\b\nc\td\x01"};
  e.seed = 4000000000u;
  e.passes = 8;
  e.size = "64x32";
  e.samples = {{"beauty.diffuse_samples", 64}};
  e.nodes = {{"hit", "FirstHit", false, 0, 0.25}, {"comp", "Composite", true, 1.5, 2.125}};
  e.ms = 1234.5;
  return e;
}

void touchAgo(const std::string& path, int seconds) {
  std::ofstream(path) << "x";
  fs::last_write_time(path, fs::file_time_type::clock::now() - std::chrono::seconds(seconds));
}

}  // namespace

TEST(BatchManifest, EntriesRoundTripThroughJsonLines) {
  test::TempDir dir;
  test::writeText(dir.file("o.exr"), "12345");
  Entry e = doneEntry("head_gain-0.5", "k1");
  e.outputs = {recordOf(dir.file("o.exr"), dir.path().string())};
  EXPECT_EQ(e.outputs[0].path, "o.exr");
  EXPECT_EQ(e.outputs[0].bytes, 5u);
  const std::string line = toJsonLine(e);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  Entry back;
  ASSERT_TRUE(parseJsonLine(line, back)) << line;
  EXPECT_EQ(back.item, e.item);
  EXPECT_EQ(back.index, 4u);
  EXPECT_EQ(back.slurm, "17_1");
  EXPECT_EQ(back.inputs, e.inputs);
  EXPECT_EQ(back.overrides, e.overrides);
  EXPECT_EQ(back.seed, e.seed);
  EXPECT_EQ(back.passes, 8);
  EXPECT_NE(line.find("\"passes\":8,"), std::string::npos) << line;
  EXPECT_EQ(line.find("\"frames\""), std::string::npos) << line;
  EXPECT_EQ(back.samples, e.samples);
  ASSERT_EQ(back.nodes.size(), 2u);
  EXPECT_FALSE(back.nodes[0].executed);
  EXPECT_TRUE(back.nodes[1].executed);
  EXPECT_DOUBLE_EQ(back.nodes[1].cpuMs, 2.125);
  ASSERT_EQ(back.outputs.size(), 1u);
  EXPECT_EQ(back.outputs[0].mtime, e.outputs[0].mtime);
  EXPECT_DOUBLE_EQ(back.ms, 1234.5);
  // A line cut short by a kill, or something else entirely, is not an entry.
  for (size_t cut : {size_t(1), line.size() / 2, line.size() - 1})
    EXPECT_FALSE(parseJsonLine(line.substr(0, cut), back)) << cut;
  EXPECT_FALSE(parseJsonLine("{\"hello\": 1}", back));
  EXPECT_FALSE(parseJsonLine("", back));
}

TEST(BatchManifest, ReadsEveryShardAndSkipsATornLine) {
  test::TempDir dir;
  {
    ManifestWriter a(manifestPath(dir.path().string(), 0, 2));
    a.append(doneEntry("x", "k"));
  }
  // Shard 1's task was killed in the middle of a line; the next run appends after it.
  const std::string b = manifestPath(dir.path().string(), 1, 2);
  const std::string line = toJsonLine(doneEntry("y", "k"));
  test::writeText(b, line + "\n" + line.substr(0, 40));
  {
    ManifestWriter again(b);
    again.append(doneEntry("z", "k"));
  }
  test::writeText(dir.file("notes.jsonl"), line + "\n");  // not a manifest: not read
  std::vector<std::string> items;
  for (const auto& e : readManifests(dir.path().string())) items.push_back(e.item);
  EXPECT_EQ(items, (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(fs::path(b).filename(), "manifest.1-of-2.jsonl");
}

TEST(BatchManifest, AnItemIsUpToDateOnlyWithItsKeyAndItsFilesAsWritten) {
  test::TempDir dir;
  const std::string out = dir.path().string();
  test::writeText(dir.file("a.exr"), "pixels");
  test::writeText(dir.file("a.png"), "png");
  Entry done = doneEntry("a", "K");
  done.outputs = {recordOf(dir.file("a.exr"), out), recordOf(dir.file("a.png"), out)};
  Entry started = done;
  started.event = "started";
  EXPECT_FALSE(decide("a", "K", {}, out).upToDate);
  EXPECT_EQ(decide("a", "K", {}, out).why, "never rendered");
  EXPECT_EQ(decide("a", "K", {started}, out).why, "interrupted or still running");
  EXPECT_TRUE(decide("a", "K", {started, done}, out).upToDate);
  EXPECT_FALSE(decide("b", "K", {started, done}, out).upToDate);  // another item's entry
  EXPECT_FALSE(decide("a", "K2", {done}, out).upToDate);          // graph, inputs, seed or build
  EXPECT_NE(decide("a", "K2", {done}, out).why.find("changed"), std::string::npos);
  // A file replaced since (a later render with other settings) or gone: render again.
  fs::last_write_time(dir.file("a.png"),
                      fs::last_write_time(dir.file("a.png")) + std::chrono::seconds(5));
  EXPECT_FALSE(decide("a", "K", {done}, out).upToDate);
  done.outputs[1] = recordOf(dir.file("a.png"), out);
  EXPECT_TRUE(decide("a", "K", {done}, out).upToDate);
  fs::remove(dir.file("a.exr"));
  EXPECT_EQ(decide("a", "K", {done}, out).why, "an output is missing or was replaced");
}

TEST(BatchManifest, TheKeyChangesWithEveryPartItCovers) {
  const KeyParts base{"b1", "g1", {{"v.raw", "h1"}}, 1, 8};
  const std::string k = itemKey(base);
  EXPECT_EQ(itemKey(base), k);
  KeyParts p = base;
  p.build = "b2";
  EXPECT_NE(itemKey(p), k);
  p = base;
  p.graphHash = "g2";
  EXPECT_NE(itemKey(p), k);
  p = base;
  p.inputs[0].second = "h2";
  EXPECT_NE(itemKey(p), k);
  p = base;
  p.seed = 2;
  EXPECT_NE(itemKey(p), k);
  p = base;
  p.passes = 9;
  EXPECT_NE(itemKey(p), k);
}

TEST(BatchManifest, FilesAreHashedOncePerVersion) {
  test::TempDir dir;
  const std::string f = dir.file("vol.raw");
  std::string data(3'000'001, 'a');
  test::writeText(f, data);
  FileHashes h;
  const std::string first = h.of(f);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(h.of(f), first);
  EXPECT_EQ(h.filesRead(), 1);
  // One byte changed, same size, deep inside the second megabyte: another hash.
  data[1'500'000] = 'b';
  test::writeText(f, data);
  fs::last_write_time(f, fs::last_write_time(f) + std::chrono::seconds(2));
  EXPECT_NE(h.of(f), first);
  EXPECT_EQ(h.filesRead(), 2);
  EXPECT_EQ(h.of(dir.file("none")), "missing");
  // Length and single bits both count.
  EXPECT_NE(hashText(std::string(8, '\0')), hashText(std::string(9, '\0')));
  EXPECT_NE(hashText("abcdefgh12345678"), hashText("abcdefgh12345679"));
  EXPECT_NE(hashText("abcdefgh"), hashText("abcdefgi"));
}

TEST(BatchManifest, StaleTemporariesOfAnItemsOwnFilesGo) {
  test::TempDir dir;
  const std::string target = dir.file("head_gain-0.exr");
  EXPECT_TRUE(isTemporaryOf(".head_gain-0.tmp-123-0.exr", target));
  EXPECT_FALSE(isTemporaryOf(".head_gain-0.5.tmp-123-0.exr", target));  // item gain 0.5's
  EXPECT_FALSE(isTemporaryOf(".head_gain-0.tmp-123-0.png", target));
  EXPECT_FALSE(isTemporaryOf(".head_gain-0.tmp-12a-0.exr", target));
  EXPECT_FALSE(isTemporaryOf(".head_gain-0.tmp--0.exr", target));
  EXPECT_FALSE(isTemporaryOf("head_gain-0.tmp-1-0.exr", target));
  touchAgo(dir.file(".head_gain-0.tmp-99-3.exr"), 60);    // a killed run's
  touchAgo(dir.file(".head_gain-0.5.tmp-99-4.exr"), 60);  // another item's: not ours to touch
  touchAgo(dir.file(".head_gain-0.tmp-98-0.exr.keep"), 60);
  const auto runStart = fs::file_time_type::clock::now() - std::chrono::seconds(10);
  touchAgo(dir.file(".head_gain-0.tmp-77-0.exr"), 0);  // a live writer's, younger than the run
  const auto removed = removeStaleTemporaries({target}, runStart);
  EXPECT_EQ(removed, (std::vector<std::string>{dir.file(".head_gain-0.tmp-99-3.exr")}));
  EXPECT_EQ(dir.listing(),
            (std::vector<std::string>{".head_gain-0.5.tmp-99-4.exr", ".head_gain-0.tmp-77-0.exr",
                                      ".head_gain-0.tmp-98-0.exr.keep"}));
}
