// strata render --shot as an animator runs it: one file per frame, numbered last before the
// extension; a frame rendered alone equals that frame rendered within the shot, bit for bit
// (its seed comes from the render's seed and its number, never from what ran before it); the
// frame and each track's value in its header; ranges and steps; and the errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "io/image_io.h"
#include "support/test_support.h"

using namespace strata;

namespace {

const char* kShot =
    "strata: 1\n"
    "name: spin\n"
    "nodes:\n"
    "  ball: {type: Volume, procedural: sphere, dims: [24, 24, 24]}\n"
    "  sky: {type: Environment, kind: gradient}\n"
    "  cam: {type: Camera, width: 16, height: 16, elevation: 20}\n"
    "  surf: {type: Surfaces, iso: [0.5], kd: 0.8, ks: 0.4}\n"
    "  hit: {type: FirstHit, volume: ball, camera: cam, surfaces: surf}\n"
    "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 4, "
    "specular_samples: 4}\n"
    "  comp: {type: Composite, layers: [{input: beauty.diffuse}, {input: beauty.specular}]}\n"
    "  out: {type: Output, image: comp, path: spin.exr}\n"
    "animation:\n"
    "  frames: [1, 4]\n"
    "  tracks:\n"
    "    cam.azimuth: [[1, 0, linear], [4, 30]]\n"
    "    comp.layers[beauty.specular].gain: [[1, 1, linear], [4, 0.5]]\n";

std::vector<std::string> names(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(ShotCli, EveryFrameIsAFileAndAFrameAloneIsTheFrameInTheShot) {
  test::TempDir dir;
  test::writeText(dir.file("spin.yaml"), kShot);
  std::string out;
  ASSERT_EQ(
      test::runStrata("render " + dir.file("spin.yaml") + " --shot -o " + dir.file("all"), &out), 0)
      << out;
  EXPECT_NE(out.find("frame 4 (4/4)"), std::string::npos) << out;
  for (const char* f : {"spin.0001.exr", "spin.0002.exr", "spin.0003.exr", "spin.0004.exr"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "all" / f)) << f << "\n" << out;
  ASSERT_EQ(
      test::runStrata("render " + dir.file("spin.yaml") + " --shot --range 3 -o " + dir.file("one"),
                      &out),
      0)
      << out;
  EXPECT_EQ(names(dir.path() / "one"), (std::vector<std::string>{"spin.0003.exr"}));
  const io::Image inShot = io::readImage(dir.file("all/spin.0003.exr"));
  const io::Image alone = io::readImage(dir.file("one/spin.0003.exr"));
  EXPECT_EQ(inShot.pixels, alone.pixels);
  EXPECT_EQ(inShot.attributes.at("strata:frame"), "3");
  EXPECT_EQ(inShot.attributes.at("strata:track:cam.azimuth"), "20");
  EXPECT_EQ(inShot.attributes.at("strata:track:comp.layers[beauty.specular].gain"),
            "0.666666666666667");
  EXPECT_EQ(inShot.attributes.at("strata:shot"), "1-4");
  // Each frame has a seed of its own, and the camera moved between them.
  const io::Image second = io::readImage(dir.file("all/spin.0002.exr"));
  EXPECT_NE(second.attributes.at("strata:seed"), inShot.attributes.at("strata:seed"));
  EXPECT_NE(second.pixels, inShot.pixels);
}

TEST(ShotCli, StepsRangesAndTheirErrors) {
  test::TempDir dir;
  test::writeText(dir.file("spin.yaml"), kShot);
  std::string out;
  ASSERT_EQ(test::runStrata("render " + dir.file("spin.yaml") + " --shot --range 1-4 --step 2 -o " +
                                dir.file("odd"),
                            &out),
            0)
      << out;
  EXPECT_EQ(names(dir.path() / "odd"),
            (std::vector<std::string>{"spin.0001.exr", "spin.0003.exr"}));
  EXPECT_EQ(
      test::runStrata(
          "render " + dir.file("spin.yaml") + " --shot --range 3-9 -o " + dir.file("bad"), &out),
      1);
  EXPECT_NE(out.find("--range 3-9 is outside the animation's frames 1-4"), std::string::npos)
      << out;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad" / "spin.0003.exr"));
  EXPECT_EQ(
      test::runStrata("render " + dir.file("spin.yaml") + " --range 2 -o " + dir.file("x"), &out),
      1);
  EXPECT_NE(out.find("--no-mp4 go with --shot"), std::string::npos) << out;
  // A still has no shot to render.
  const std::string still = std::string(kShot).substr(0, std::string(kShot).find("animation:"));
  test::writeText(dir.file("still.yaml"), still);
  EXPECT_EQ(
      test::runStrata("render " + dir.file("still.yaml") + " --shot -o " + dir.file("s"), &out), 1);
  EXPECT_NE(out.find("--shot needs an 'animation:' section"), std::string::npos) << out;
}

namespace {

// The nodes a frame of `strata render --shot --profile` took from the cache, from its table.
std::set<std::string> cachedIn(const std::string& out, int frame) {
  const size_t at = out.find("    frame " + std::to_string(frame) + " (");
  if (at == std::string::npos) return {};
  const size_t end = out.find("    frame ", at + 1);
  std::stringstream section(out.substr(at, end == std::string::npos ? end : end - at));
  std::set<std::string> ids;
  for (std::string line; std::getline(section, line);) {
    std::stringstream words(line);
    std::string id, type, gpu;
    if (words >> id >> type >> gpu && gpu == "cached") ids.insert(id);
  }
  return ids;
}

}  // namespace

TEST(ShotCli, AFrameRerunsOnlyWhatItsValuesTouchAndTheNewSamples) {
  test::TempDir dir;
  // A still camera: only a gain is keyed, so after the first frame the volume, the environment,
  // the camera, the surfaces and FirstHit come from the cache; IsoBeauty takes the frame's new
  // samples (its seed), the Composite and the Output run.
  std::string still = kShot;
  still = still.substr(0, still.find("    cam.azimuth:")) +
          "    comp.layers[beauty.specular].gain: [[1, 1, linear], [4, 0.5]]\n";
  test::writeText(dir.file("still.yaml"), still);
  std::string out;
  ASSERT_EQ(test::runStrata(
                "render " + dir.file("still.yaml") + " --shot --profile -o " + dir.file("a"), &out),
            0)
      << out;
  EXPECT_TRUE(cachedIn(out, 1).empty()) << out;
  for (int f : {2, 3, 4})
    EXPECT_EQ(cachedIn(out, f), (std::set<std::string>{"ball", "sky", "cam", "surf", "hit"}))
        << "frame " << f << "\n"
        << out;
  // A camera path: FirstHit follows the camera; the volume and the environment stay.
  test::writeText(dir.file("spin.yaml"), kShot);
  ASSERT_EQ(test::runStrata(
                "render " + dir.file("spin.yaml") + " --shot --profile -o " + dir.file("b"), &out),
            0)
      << out;
  for (int f : {2, 3, 4})
    EXPECT_EQ(cachedIn(out, f), (std::set<std::string>{"ball", "sky", "surf"}))
        << "frame " << f << "\n"
        << out;
}

TEST(ShotCli, CompareMeasuresASequencesFlickerAgainstAReferenceOrAlone) {
  // The shot against itself rendered with more passes and a variance layer: the table has
  // every layer; against itself, no error at all; alone, the flicker; a missing frame, exit 2.
  test::TempDir dir;
  std::string shot = kShot;
  shot.replace(shot.find("path: spin.exr}"), 15,
               "path: spin.exr, layers: [{input: beauty.diffuse, variance: true}]}");
  test::writeText(dir.file("spin.yaml"), shot);
  std::string out;
  ASSERT_EQ(
      test::runStrata("render " + dir.file("spin.yaml") + " --shot -o " + dir.file("a"), &out), 0)
      << out;
  ASSERT_EQ(test::runStrata(
                "render " + dir.file("spin.yaml") + " --shot --passes 4 -o " + dir.file("r"), &out),
            0)
      << out;
  ASSERT_EQ(test::runStrata("compare " + dir.file("a/spin.exr") + " " + dir.file("r/spin.exr") +
                                " --sequence --range 1-4",
                            &out),
            0)
      << out;
  EXPECT_NE(out.find("4 frames"), std::string::npos) << out;
  EXPECT_NE(out.find("temporal_rmse"), std::string::npos) << out;
  const size_t row = out.find("\ndiffuse ");
  ASSERT_NE(row, std::string::npos) << out;
  EXPECT_NE(out.substr(row, out.find('\n', row + 1) - row).find(" out"), std::string::npos)
      << "the reference's diffuse_var is subtracted: " << out;
  ASSERT_EQ(test::runStrata("compare " + dir.file("a/spin.exr") + " " + dir.file("a/spin.exr") +
                                " --sequence --range 1-4",
                            &out),
            0);
  EXPECT_NE(out.find("\nbeauty                            0              0"), std::string::npos)
      << out;
  ASSERT_EQ(test::runStrata("compare " + dir.file("a/spin.exr") + " --sequence --range 1-4", &out),
            0);
  EXPECT_NE(out.find("flicker"), std::string::npos) << out;
  EXPECT_EQ(test::runStrata("compare " + dir.file("a/spin.exr") + " --sequence --range 1-5", &out),
            2);
  EXPECT_NE(out.find("spin.0005.exr"), std::string::npos) << out;
}

TEST(ShotCli, ThePngFramesBecomeAnMp4PreviewWhereFfmpegIsInstalled) {
  // setup.sh installs ffmpeg (and ffprobe, which reads the movie back here).
  test::TempDir dir;
  std::string g = kShot;
  // An odd size: yuv420p needs even sides, so the preview pads to 26x26.
  g.replace(g.find("width: 16, height: 16"), 21, "width: 25, height: 25");
  g.replace(g.find("path: spin.exr}"), 15, "path: spin.exr, png: spin.####.png}");
  test::writeText(dir.file("spin.yaml"), g);
  std::string out;
  ASSERT_EQ(
      test::runStrata("render " + dir.file("spin.yaml") + " --shot -o " + dir.file("all"), &out), 0)
      << out;
  const auto movie = dir.path() / "all" / "spin.mp4";
  ASSERT_TRUE(std::filesystem::exists(movie)) << out;
  EXPECT_NE(out.find("spin.mp4 (4 frames at 24 fps)"), std::string::npos) << out;
  std::string probe;
  ASSERT_EQ(test::runCommand("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                             "stream=nb_read_frames,r_frame_rate,width,height -of default=nw=1 " +
                                 movie.string(),
                             &probe),
            0)
      << probe;
  for (const char* want : {"width=26", "height=26", "r_frame_rate=24/1", "nb_read_frames=4"})
    EXPECT_NE(probe.find(want), std::string::npos) << want << "\n" << probe;
  // Nothing of the encode is left beside it.
  for (const auto& n : names(dir.path() / "all"))
    EXPECT_TRUE(n.ends_with(".png") || n.ends_with(".exr") || n == "spin.mp4") << n;

  // Every 2nd frame of 1-3: two frames, each held two frames of the shot (12 fps), named for
  // the range.
  ASSERT_EQ(test::runStrata("render " + dir.file("spin.yaml") + " --shot --range 1-3 --step 2 -o " +
                                dir.file("step"),
                            &out),
            0)
      << out;
  EXPECT_NE(out.find("spin.0001-0003.mp4 (2 frames at 12 fps)"), std::string::npos) << out;

  // Without ffmpeg on PATH: the frames, and a line saying why there is no movie.
  ASSERT_EQ(test::runStrataWith(
                "env PATH=/nonexistent",
                "render " + dir.file("spin.yaml") + " --shot -o " + dir.file("bare"), &out),
            0)
      << out;
  EXPECT_NE(out.find("no MP4 preview: ffmpeg is not on PATH"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bare" / "spin.mp4"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "bare" / "spin.0004.png"));
  // --no-mp4: none asked for; and only with --shot.
  ASSERT_EQ(
      test::runStrata("render " + dir.file("spin.yaml") + " --shot --no-mp4 -o " + dir.file("none"),
                      &out),
      0)
      << out;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "none" / "spin.mp4"));
  EXPECT_EQ(out.find("MP4"), std::string::npos) << out;
  EXPECT_NE(
      test::runStrata("render " + dir.file("spin.yaml") + " --no-mp4 -o " + dir.file("x"), &out),
      0);
  EXPECT_NE(out.find("--no-mp4 go with --shot"), std::string::npos) << out;
}

namespace {

// RMSE of channel `name` between two EXRs of one size.
double channelRmse(const io::Image& a, const io::Image& b, const std::string& name) {
  const auto ia = std::find(a.channels.begin(), a.channels.end(), name);
  const auto ib = std::find(b.channels.begin(), b.channels.end(), name);
  EXPECT_NE(ia, a.channels.end()) << name;
  EXPECT_NE(ib, b.channels.end()) << name;
  if (ia == a.channels.end() || ib == b.channels.end()) return -1;
  const size_t ca = size_t(ia - a.channels.begin()), cb = size_t(ib - b.channels.begin());
  const size_t na = a.channels.size(), nb = b.channels.size();
  double s = 0;
  const size_t n = size_t(a.width) * a.height;
  for (size_t p = 0; p < n; ++p) {
    const double d = a.pixels[p * na + ca] - b.pixels[p * nb + cb];
    s += d * d;
  }
  return std::sqrt(s / double(n));
}

}  // namespace

TEST(ShotCli, ReuseAlongTheShotCarriesEstimatesAndIsDeterministicForARange) {
  test::TempDir dir;
  std::string g = kShot;
  g.replace(g.find("path: spin.exr}"), 15, "path: spin.exr, layers: [beauty.diffuse]}");
  g.replace(g.find("width: 16, height: 16"), 21, "width: 48, height: 48");
  test::writeText(dir.file("spin.yaml"), g);
  auto render = [&](const std::string& args, const std::string& out) {
    std::string log;
    EXPECT_EQ(test::runStrata("render " + dir.file("spin.yaml") + " --shot --no-mp4 " + args +
                                  " -o " + dir.file(out),
                              &log),
              0)
        << log;
    return log;
  };
  render("--reuse 8", "a");
  render("--reuse 8", "b");
  // The same range twice: the same frames, bit for bit.
  for (const char* f : {"spin.0001.exr", "spin.0004.exr"})
    EXPECT_EQ(io::readImage(dir.file(std::string("a/") + f)).pixels,
              io::readImage(dir.file(std::string("b/") + f)).pixels)
        << f;
  // A range from frame 3 with two frames of warm-up renders 1 and 2 first, unwritten: its
  // frames are then the whole shot's, bit for bit (the same history, the same passes).
  const std::string log = render("--reuse 8 --range 3-4 --warmup 2", "late");
  EXPECT_NE(log.find("2 frame(s) before 3 rendered first as history"), std::string::npos) << log;
  EXPECT_EQ(names(dir.path() / "late"),
            (std::vector<std::string>{"spin.0003.exr", "spin.0004.exr"}));
  const io::Image late = io::readImage(dir.file("late/spin.0004.exr"));
  EXPECT_EQ(late.pixels, io::readImage(dir.file("a/spin.0004.exr")).pixels);
  EXPECT_EQ(late.attributes.at("strata:reuse_history"), "8");
  // Frame 4 carries three frames of diffuse light reprojected across the orbit's 10° steps:
  // against 64 passes of it, its error is well under one pass's (about half: 4 passes' worth
  // minus what a disocclusion starts over).
  render("--range 4 --passes 64", "ref");
  render("--range 4", "alone");
  const io::Image ref = io::readImage(dir.file("ref/spin.0004.exr"));
  const double carried = channelRmse(io::readImage(dir.file("a/spin.0004.exr")), ref, "diffuse.R");
  const double alone =
      channelRmse(io::readImage(dir.file("alone/spin.0004.exr")), ref, "diffuse.R");
  std::cout << "diffuse RMSE at frame 4: alone " << alone << ", carried " << carried << "\n";
  EXPECT_LT(carried, alone / 1.4);
}

TEST(ShotCli, SameSeedGivesEveryFrameTheRendersSeed) {
  // --same-seed: the noise sticks to the screen (each frame draws the render seed's samples);
  // the frames still differ where the camera moved.
  test::TempDir dir;
  test::writeText(dir.file("spin.yaml"), kShot);
  std::string out;
  ASSERT_EQ(
      test::runStrata("render " + dir.file("spin.yaml") +
                          " --shot --same-seed --seed 7 --range 1-2 --no-mp4 -o " + dir.file("s"),
                      &out),
      0)
      << out;
  const io::Image a = io::readImage(dir.file("s/spin.0001.exr"));
  const io::Image b = io::readImage(dir.file("s/spin.0002.exr"));
  EXPECT_EQ(a.attributes.at("strata:seed"), "7");
  EXPECT_EQ(b.attributes.at("strata:seed"), "7");
  EXPECT_NE(a.pixels, b.pixels);
}

namespace {

// Two nested spheres in a medium, the camera turning 10° a frame: Scatter's layer alone.
std::string scatterShot(const std::string& history) {
  return "strata: 1\nname: glow\nnodes:\n"
         "  ball: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
         "  sky: {type: Environment, kind: gradient}\n"
         "  tf: {type: TransferFunction, opacity: [[0, 0], [0.25, 0], [0.3, 0.05], [1, 0.1]]}\n"
         "  cam: {type: Camera, width: 32, height: 32, elevation: 20}\n"
         "  surf: {type: Surfaces, iso: [0.3, 0.6], kd: 0.8, kt: 0.8}\n"
         "  hit: {type: FirstHit, volume: ball, camera: cam, surfaces: surf}\n"
         "  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 2, "
         "secondary: 1, view_history: " +
         history +
         "}\n"
         "  comp: {type: Composite, layers: [{input: sss}]}\n"
         "  out: {type: Output, image: comp, path: g.exr, layers: [sss]}\n"
         "animation:\n  frames: [1, 4]\n  tracks:\n    cam.azimuth: [[1, 0, linear], [4, 30]]\n";
}

}  // namespace

TEST(ShotCli, ReuseDrawsEachFramesOwnSamplesAndCarriesTheScatteringLayer) {
  test::TempDir dir;
  auto render = [&](const std::string& graph, const std::string& args, const std::string& out) {
    std::string log;
    EXPECT_EQ(test::runStrata(
                  "render " + dir.file(graph) + " --shot --no-mp4 " + args + " -o " + dir.file(out),
                  &log),
              0)
        << log;
  };
  auto scatter = [&](const std::string& file) {
    const io::Image im = io::readImage(dir.file(file));
    const auto c = std::find(im.channels.begin(), im.channels.end(), "scatter.R");
    EXPECT_NE(c, im.channels.end()) << file;
    std::vector<float> v;
    for (size_t p = 0; p < size_t(im.width) * im.height; ++p)
      v.push_back(im.pixels[p * im.channels.size() + size_t(c - im.channels.begin())]);
    return v;
  };
  // view_history 0: Scatter starts over on every frame, so a frame's layer is its own passes
  // alone: the shot's pass 3 at frame 4 whichever range renders it (no warm-up needed), and
  // never pass 0's samples again, which a one-seed render draws at every frame.
  test::writeText(dir.file("reset.yaml"), scatterShot("0"));
  render("reset.yaml", "--reuse 8", "whole");
  render("reset.yaml", "--reuse 8 --range 4 --warmup 0", "alone");
  render("reset.yaml", "--same-seed --range 4", "stuck");
  EXPECT_EQ(scatter("whole/g.0004.exr"), scatter("alone/g.0004.exr"));
  EXPECT_NE(scatter("whole/g.0004.exr"), scatter("stuck/g.0004.exr"));
  // The default view_history (4 passes) carries the layer across the orbit's 10° steps: frame
  // 4 against 64 passes of it is under 1/1.7 of one frame's error (about 4 passes carried, less
  // what the orbit disoccludes; measured 0.019 against 0.045).
  test::writeText(dir.file("carry.yaml"), scatterShot("4"));
  render("carry.yaml", "--reuse 8", "carried");
  render("carry.yaml", "--range 4", "own");
  render("carry.yaml", "--range 4 --passes 64 --seed 9", "ref");
  const io::Image ref = io::readImage(dir.file("ref/g.0004.exr"));
  const double carried =
      channelRmse(io::readImage(dir.file("carried/g.0004.exr")), ref, "scatter.R");
  const double own = channelRmse(io::readImage(dir.file("own/g.0004.exr")), ref, "scatter.R");
  std::cout << "scatter RMSE at frame 4: alone " << own << ", carried " << carried << "\n";
  EXPECT_LT(carried, own / 1.7);
}
