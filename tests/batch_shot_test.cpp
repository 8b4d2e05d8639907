// Shots on the farm: `strata batch` with `shot:` renders one item per frame in any shard and
// resumes frame by frame; with reuse along the shot (the graph's `reuse:` or the jobs file's) a
// shard renders the frames before its run as history, unwritten, so that a warm-up as long as
// the shot before it gives the one-shard frames bit for bit.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "io/image_io.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;
namespace fs = std::filesystem;

namespace {

// The analytic sphere, 16², as batch_cli_test's: a 4-frame shot, the camera turning 30 -> 60.
std::string ball(const std::string& animationExtra = "") {
  std::string y = test::sphereScene("iso: [0.5]", "kind: gradient", 16, test::kTwoLayerComposite,
                                    "beauty.diffuse, beauty.specular", 4, 4);
  y.replace(y.find("path: o.exr"), 11, "path: ball.exr, png: ball.png");
  return y + "animation:\n  frames: [1, 4]\n" + animationExtra +
         "  tracks:\n    cam.azimuth: [[1, 30, linear], [4, 60]]\n";
}

// `strata ARGS`, which must succeed; its output.
std::string run(const std::string& args) {
  std::string out;
  EXPECT_EQ(test::runStrata(args, &out), 0) << args << "\n" << out;
  return out;
}

std::string frameFile(const std::string& stem, int f) {
  return stem + ".000" + std::to_string(f) + ".exr";
}

}  // namespace

TEST(BatchShot, AShotRendersFrameByFrameInAnyShardAndResumes) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), ball());
  test::writeText(dir.file("j.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\nvary: {surf.kd: [0.5, 0.8]}\nshot: true\n");
  std::string out;
  out = run("batch " + dir.file("j.yaml") + " -o " + dir.file("one"));
  for (const char* s : {"2/3", "0/3", "1/3"})
    out = run("batch " + dir.file("j.yaml") + " -o " + dir.file("two") + " --shard " + s);
  // `strata render --shot` of the same graph at kd 0.5: the same frames, bit for bit (a frame's
  // seed comes from the seed and its number, never from the shard or the order).
  out = run("render " + dir.file("ball.yaml") + " --shot --set surf.kd=0.5 -o " + dir.file("shot"));
  for (int f = 1; f <= 4; ++f)
    for (const char* kd : {"0.5", "0.8"}) {
      const std::string name = frameFile(std::string("ball_kd-") + kd, f);
      const io::Image a = io::readImage(dir.file("one/" + name));
      const io::Image b = io::readImage(dir.file("two/" + name));
      EXPECT_EQ(a.pixels, b.pixels) << name;
      EXPECT_EQ(a.attributes.at("strata:frame"), std::to_string(f));
      EXPECT_EQ(a.attributes.at("strata:track:cam.azimuth"), std::to_string(20 + 10 * f));
      EXPECT_EQ(a.attributes.count("strata:reuse_history"), 0u) << name;
      EXPECT_TRUE(fs::exists(dir.file("one/" + name.substr(0, name.size() - 4) + ".png"))) << name;
      if (std::string(kd) == "0.5") {
        EXPECT_EQ(a.pixels, io::readImage(dir.file("shot/" + frameFile("ball", f))).pixels) << name;
      }
    }
  // Resumed frame by frame: everything is up to date; one frame's file gone, that frame alone.
  out = run("batch " + dir.file("j.yaml") + " -o " + dir.file("one"));
  EXPECT_EQ(out.find(": ok,"), std::string::npos) << out;
  fs::remove(dir.file("one/ball_kd-0.8.0003.exr"));
  out = run("batch " + dir.file("j.yaml") + " -o " + dir.file("one"));
  EXPECT_NE(out.find("ball_kd-0.8.0003: ok"), std::string::npos) << out;
  EXPECT_EQ(out.find("ball_kd-0.8.0002: ok"), std::string::npos) << out;
  // A graph without a shot is refused, naming it, before anything renders.
  test::writeText(dir.file("still.yaml"),
                  test::sphereScene("iso: [0.5]", "kind: gradient", 16, test::kTwoLayerComposite,
                                    "beauty.diffuse", 4, 4));
  test::writeText(dir.file("s.yaml"), "strata-jobs: 1\ngraphs: [still.yaml]\nshot: true\n");
  EXPECT_NE(test::runStrata("batch " + dir.file("s.yaml") + " -o " + dir.file("three"), &out), 0);
  EXPECT_NE(out.find("'still.yaml' has no 'animation:' section"), std::string::npos) << out;
}

TEST(BatchShot, ReuseAlongTheShotRendersAShardsHistoryFirstAndResumesWithIt) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), ball("  reuse: {history: 8, warmup: 2}\n"));
  test::writeText(dir.file("j.yaml"), "strata-jobs: 1\ngraphs: [ball.yaml]\nshot: true\n");
  std::string out;
  out = run("batch " + dir.file("j.yaml") + " -o " + dir.file("one"));
  // The whole shot in one shard carries its estimates from frame 1 on, with nothing to warm.
  EXPECT_EQ(out.find("rendered first as history"), std::string::npos) << out;
  // Shard 1 of 2 gets frames 3-4: it renders 1 and 2 first as their history, unwritten.
  out = run("batch " + dir.file("j.yaml") + " -o " + dir.file("two") + " --shard 1/2");
  EXPECT_NE(out.find("ball.0003: reuse along the shot: frames 1-2 rendered first as history"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(dir.file("two/" + frameFile("ball", 1))));
  EXPECT_FALSE(fs::exists(dir.file("two/" + frameFile("ball", 2))));
  out = run("batch " + dir.file("j.yaml") + " -o " + dir.file("two") + " --shard 0/2");
  EXPECT_EQ(out.find("rendered first as history"), std::string::npos) << out;
  // `strata render --shot` of the graph: its reuse, its frames.
  out = run("render " + dir.file("ball.yaml") + " --shot --no-mp4 -o " + dir.file("shot"));
  // Without reuse but with the seed reuse keeps (the render's, not one per frame).
  out = run("render " + dir.file("ball.yaml") + " --shot --reuse 0 --same-seed --no-mp4 -o " +
            dir.file("alone"));
  for (int f = 1; f <= 4; ++f) {
    const std::string name = frameFile("ball", f);
    const io::Image a = io::readImage(dir.file("one/" + name));
    // Two frames of warm-up are the whole shot before frame 3: every frame, in any shard, is
    // the one-shard frame and `render --shot`'s, bit for bit.
    EXPECT_EQ(a.pixels, io::readImage(dir.file("two/" + name)).pixels) << name;
    EXPECT_EQ(a.pixels, io::readImage(dir.file("shot/" + name)).pixels) << name;
    EXPECT_EQ(a.attributes.at("strata:reuse_history"), "8") << name;
    EXPECT_EQ(a.attributes.at("strata:reuse_from_frame"), "1") << name;
    // The first frame has no past; every later one carries it (and draws its own samples),
    // so it differs from the frame rendered on its own with the same seed.
    const io::Image own = io::readImage(dir.file("alone/" + name));
    if (f == 1)
      EXPECT_EQ(a.pixels, own.pixels) << name;
    else
      EXPECT_NE(a.pixels, own.pixels) << name;
  }
  // A resumed frame renders the warm-up before it again: frame 3 gone, frames 1-2 are history
  // (not items: they stay up to date), and frame 3 comes back as it was.
  fs::remove(dir.file("one/" + frameFile("ball", 3)));
  const io::Image before = io::readImage(dir.file("two/" + frameFile("ball", 3)));
  out = run("batch " + dir.file("j.yaml") + " -o " + dir.file("one"));
  EXPECT_NE(out.find("ball.0003: reuse along the shot: frames 1-2 rendered first as history"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("ball.0003: ok"), std::string::npos) << out;
  EXPECT_EQ(out.find("ball.0002: ok"), std::string::npos) << out;
  EXPECT_EQ(out.find("ball.0004: ok"), std::string::npos) << out;
  EXPECT_EQ(io::readImage(dir.file("one/" + frameFile("ball", 3))).pixels, before.pixels);
}

TEST(BatchShot, TheJobsFileSetsTheShotsReuseAndWarmUp) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), ball("  reuse: {history: 8, warmup: 2}\n"));
  std::string out;
  // `reuse: 0`: every frame on its own, as a graph without `reuse:` renders it.
  test::writeText(dir.file("off.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\nshot: {range: 2-3, reuse: 0}\n");
  out = run("batch " + dir.file("off.yaml") + " -o " + dir.file("off"));
  out = run("render " + dir.file("ball.yaml") + " --shot --reuse 0 --range 2-3 --no-mp4 -o " +
            dir.file("alone"));
  for (int f = 2; f <= 3; ++f) {
    const io::Image a = io::readImage(dir.file("off/" + frameFile("ball", f)));
    EXPECT_EQ(a.pixels, io::readImage(dir.file("alone/" + frameFile("ball", f))).pixels);
    EXPECT_EQ(a.attributes.count("strata:reuse_history"), 0u);
  }
  // `warmup: 0`: a shard starts its run cold, so its first frame is another image than the
  // whole shot's, and says where its history began.
  test::writeText(dir.file("cold.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\nshot: {warmup: 0}\n");
  out = run("batch " + dir.file("cold.yaml") + " -o " + dir.file("cold") + " --shard 1/2");
  EXPECT_EQ(out.find("rendered first as history"), std::string::npos) << out;
  out = run("render " + dir.file("ball.yaml") + " --shot --no-mp4 -o " + dir.file("shot"));
  const io::Image cold = io::readImage(dir.file("cold/" + frameFile("ball", 3)));
  EXPECT_NE(cold.pixels, io::readImage(dir.file("shot/" + frameFile("ball", 3))).pixels);
  EXPECT_EQ(cold.attributes.at("strata:reuse_from_frame"), "3");
  // Out of range, or not a number: errors at their line, before anything renders.
  test::writeText(dir.file("bad.yaml"),
                  "strata-jobs: 1\ngraphs: [ball.yaml]\nshot: {reuse: -1, warmup: many}\n");
  EXPECT_NE(test::runStrata("batch " + dir.file("bad.yaml") + " -o " + dir.file("bad"), &out), 0);
  EXPECT_NE(out.find("bad.yaml:3:15: shot 'reuse' expects"), std::string::npos) << out;
  EXPECT_NE(out.find("bad.yaml:3:27: shot 'warmup' expects"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir.file("bad/ball.0001.exr")));
}
