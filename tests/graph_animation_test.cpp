// A graph's `animation:` section as a user writes it: tracks keyed by --set's names, checked at
// load (a key out of order, a target that does not exist, a value the parameter refuses at a
// key or only between keys where a spline overshoots) with file:line:col, applied per frame,
// and saved back whole; and the shot's frame naming, ranges and seeds. A still stays a still.
#include <gtest/gtest.h>

#include "anim/animation.h"
#include "graph/graph_animation.h"
#include "graph/graph_text_save.h"
#include "graph/graph_yaml.h"
#include "nodes.h"

using namespace strata;

namespace {

const std::string kNodes =
    "strata: 1\n"
    "name: shot\n"
    "nodes:\n"
    "  ball: {type: Volume, procedural: sphere, dims: [16, 16, 16]}\n"
    "  sky: {type: Environment, kind: gradient}\n"
    "  cam: {type: Camera, width: 16, height: 16, azimuth: 30, elevation: 20}\n"
    "  surf: {type: Surfaces, iso: [0.5]}\n"
    "  hit: {type: FirstHit, volume: ball, camera: cam, surfaces: surf}\n"
    "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
    "  comp: {type: Composite, layers: [{input: beauty.diffuse}, {input: beauty.specular}]}\n"
    "  out: {type: Output, image: comp, path: shot.exr}\n";

Graph load(const std::string& animation, Diagnostics& d) {
  return parseGraph(kNodes + animation, "shot.yaml", builtinRegistry(), d);
}

double number(const Graph& g, const std::string& node, const std::string& param) {
  const Value& v = g.find(node)->param(param)->value;
  if (const auto* x = std::get_if<double>(&v)) return *x;
  return double(std::get<int64_t>(v));
}

}  // namespace

TEST(GraphAnimation, AStillHasNoneAndSavesWithoutOne) {
  Diagnostics d;
  const Graph g = load("", d);
  ASSERT_TRUE(d.ok()) << d.str();
  EXPECT_FALSE(g.animation);
  EXPECT_EQ(saveGraph(g, builtinRegistry()).find("animation"), std::string::npos);
}

TEST(GraphAnimation, TracksApplyTheirValueAtEachFrame) {
  Diagnostics d;
  Graph g = load(
      "animation:\n"
      "  frames: [1, 10]\n"
      "  fps: 25\n"
      "  tracks:\n"
      "    cam.azimuth: [[1, 0, linear], [10, 90]]\n"
      "    comp.layers[beauty.specular].gain: [[1, 1, constant], [5, 0.25]]\n"
      "    cam.target: [[1, [0, 0, 0], linear], [10, [0, 0, 0.09]]]\n",
      d);
  ASSERT_TRUE(d.ok()) << d.str();
  ASSERT_TRUE(g.animation);
  EXPECT_EQ(g.animation->first, 1);
  EXPECT_EQ(g.animation->last, 10);
  EXPECT_DOUBLE_EQ(g.animation->fps, 25);
  ASSERT_EQ(g.animation->tracks.size(), 3u);
  std::vector<std::pair<std::string, std::string>> applied;
  Graph f4 = g;
  ASSERT_EQ(applyAnimationFrame(f4, builtinRegistry(), 4, &applied), "");
  EXPECT_DOUBLE_EQ(number(f4, "cam", "azimuth"), 30);  // 3/9 of the way to 90
  const auto& target = std::get<std::vector<double>>(f4.find("cam")->param("target")->value);
  EXPECT_NEAR(target[2], 0.03, 1e-12);
  ASSERT_EQ(applied.size(), 3u);
  EXPECT_EQ(applied[0].first, "cam.azimuth");
  EXPECT_EQ(applied[0].second, "30");
  EXPECT_EQ(applied[1].second, "1");  // held until frame 5
  Graph f5 = g;
  ASSERT_EQ(applyAnimationFrame(f5, builtinRegistry(), 5, &applied), "");
  const auto& layer = f5.find("comp")->input("layers")->links[1];
  ASSERT_EQ(layer.attrs.size(), 1u);
  EXPECT_EQ(layer.attrs[0].name, "gain");
  EXPECT_DOUBLE_EQ(std::get<double>(layer.attrs[0].value), 0.25);
}

TEST(GraphAnimation, KeysWrittenAsMapsWithInterpolationAndEase) {
  Diagnostics d;
  Graph g = load(
      "animation:\n"
      "  frames: [0, 20]\n"
      "  tracks:\n"
      "    cam.distance:\n"
      "      - {frame: 0, value: 2, interp: linear, ease: in-out}\n"
      "      - {frame: 20, value: 3}\n",
      d);
  ASSERT_TRUE(d.ok()) << d.str();
  EXPECT_DOUBLE_EQ(g.animation->fps, 24);  // the default
  ASSERT_EQ(applyAnimationFrame(g, builtinRegistry(), 5), "");
  // t = ¼ eased by t²(3 - 2t) = 5/32.
  EXPECT_NEAR(number(g, "cam", "distance"), 2 + 5.0 / 32, 1e-12);
}

TEST(GraphAnimation, BadTracksAreErrorsAtTheirLineNamingTheTrack) {
  struct Case {
    std::string animation, want;
  };
  const std::vector<Case> cases = {
      {"animation:\n  frames: [1, 9]\n  tracks:\n    cam.azimuth: [[5, 0], [2, 10]]\n",
       "shot.yaml:15:27: track 'cam.azimuth': key 1 (frame 2) comes before key 0 (frame 5): "
       "keys are listed by strictly increasing frame"},
      {"animation:\n  frames: [1, 9]\n  tracks:\n    cam.azimuth: [[1, 0], [1, 10]]\n",
       "shot.yaml:15:27: track 'cam.azimuth': key 1 (frame 1) repeats the frame of key 0"},
      {"animation:\n  frames: [1, 9]\n  tracks:\n    cam.azimuht: [[1, 0], [9, 10]]\n",
       "shot.yaml:15:5: track 'cam.azimuht' at its key of frame 1 (value 0): "},
      {"animation:\n  frames: [1, 9]\n  tracks:\n    cam.elevation: [[1, 0], [9, 95]]\n",
       "shot.yaml:15:5: track 'cam.elevation' at its key of frame 9 (value 95): "},
      // Catmull-Rom through 0, 80, 80, 0 rises to 90 between the middle keys: past 89.9.
      {"animation:\n  frames: [1, 4]\n  tracks:\n    cam.elevation: [[1, 0, catmull-rom], "
       "[2, 80, catmull-rom], [3, 80, catmull-rom], [4, 0]]\n",
       "shot.yaml:15:5: track 'cam.elevation' between its keys, at frame 2.5 (value 90): "},
      {"animation:\n  frames: [1, 9]\n  tracks:\n    out.path: [[1, 0], [9, 1]]\n",
       "shot.yaml:15:5: track 'out.path': Output's 'path' is path, not a number a track can key"},
      {"animation:\n  frames: [9, 1]\n  tracks: {}\n",
       "shot.yaml:13:11: 'frames' ends (1) before it starts (9)"},
      {"animation:\n  frames: [1, 9]\n  track: {}\n",
       "shot.yaml:14:3: unknown key 'track' in 'animation' — did you mean 'tracks'?"},
      {"animation:\n  frames: [1, 9]\n  tracks:\n    cam.azimuth: [[1, 0, smooth], [9, 10]]\n",
       "shot.yaml:15:26: track 'cam.azimuth': interpolation 'smooth' is not one of constant, "
       "linear, bezier or catmull-rom"},
      {"animation:\n  frames: [1, 9]\n  tracks:\n    cam.target: [[1, [0, 0, 0]], [9, 1]]\n",
       "shot.yaml:15:34: track 'cam.target': every key has 3 component(s), as the first; this "
       "one has 1"},
  };
  for (const auto& c : cases) {
    Diagnostics d;
    load(c.animation, d);
    ASSERT_FALSE(d.ok()) << c.animation;
    EXPECT_EQ(d.str().rfind(c.want, 0), 0u) << "got: " << d.str() << "want: " << c.want;
  }
}

TEST(GraphAnimation, SavedBackWholeByBothSavers) {
  const std::string text = kNodes +
                           "animation:\n"
                           "  frames: [1, 10]  # the shot\n"
                           "  tracks:\n"
                           "    cam.azimuth: [[1, 0], [10, 90, linear]]\n";
  Diagnostics d;
  Graph g = parseGraph(text, "shot.yaml", builtinRegistry(), d);
  ASSERT_TRUE(d.ok()) << d.str();
  // The layout saver writes the section; what it writes loads as the same shot.
  const std::string saved = saveGraph(g, builtinRegistry());
  Diagnostics d2;
  const Graph back = parseGraph(saved, "shot.yaml", builtinRegistry(), d2);
  ASSERT_TRUE(d2.ok()) << d2.str() << saved;
  ASSERT_TRUE(back.animation);
  EXPECT_EQ(back.animation->tracks.size(), 1u);
  EXPECT_DOUBLE_EQ(back.animation->tracks[0].curves[0].at(4),
                   g.animation->tracks[0].curves[0].at(4));
  // The in-place saver changes the camera's line and leaves the section as written.
  g.find("cam")->setParam("azimuth", 45.0);
  const TextSave s = saveGraphText(g, builtinRegistry(), text);
  ASSERT_TRUE(s.preserved) << s.why;
  EXPECT_NE(s.text.find("animation:\n  frames: [1, 10]  # the shot\n  tracks:\n"
                        "    cam.azimuth: [[1, 0], [10, 90, linear]]\n"),
            std::string::npos)
      << s.text;
}

TEST(ShotFrames, RangesStepsAndTheirErrors) {
  anim::Animation a;
  a.first = 1;
  a.last = 24;
  std::vector<int64_t> f;
  ASSERT_EQ(anim::shotFrames(a, "", 1, f), "");
  EXPECT_EQ(f.size(), 24u);
  EXPECT_EQ(f.front(), 1);
  EXPECT_EQ(f.back(), 24);
  ASSERT_EQ(anim::shotFrames(a, "5-11", 3, f), "");
  EXPECT_EQ(f, (std::vector<int64_t>{5, 8, 11}));
  ASSERT_EQ(anim::shotFrames(a, "7", 1, f), "");
  EXPECT_EQ(f, (std::vector<int64_t>{7}));
  EXPECT_EQ(anim::shotFrames(a, "20-30", 1, f),
            "--range 20-30 is outside the animation's frames 1-24");
  EXPECT_EQ(anim::shotFrames(a, "0", 1, f), "--range 0 is outside the animation's frames 1-24");
  EXPECT_EQ(anim::shotFrames(a, "9-3", 1, f), "--range 9-3 ends before it starts");
  EXPECT_EQ(anim::shotFrames(a, "1..5", 1, f).rfind("--range expects FIRST-LAST", 0), 0u);
  EXPECT_EQ(anim::shotFrames(a, "", 0, f), "--step must be 1 or more, got 0");
}

TEST(ShotFrames, FileNamesCarryTheFrameLastBeforeTheExtension) {
  EXPECT_EQ(anim::framePath("head.exr", 1), "head.0001.exr");
  EXPECT_EQ(anim::framePath("out/head.exr", 12345), "out/head.12345.exr");
  EXPECT_EQ(anim::framePath("head_kd-0.7.exr", 3), "head_kd-0.7.0003.exr");
  EXPECT_EQ(anim::framePath("head.####.exr", 7), "head.0007.exr");
  EXPECT_EQ(anim::framePath("head.##.exr", 7), "head.07.exr");
  EXPECT_EQ(anim::framePath("head_%04d.png", 42), "head_0042.png");
  EXPECT_EQ(anim::framePath("take#1/head.exr", 2), "take#1/head.0002.exr");
  EXPECT_EQ(anim::framePath("head", 2), "head.0002");
}

TEST(ShotFrames, ABatchItemsSuffixGoesBeforeTheFrameNumber) {
  // head_kd-0.7.0001.exr, never head.0001_kd-0.7.exr, whatever form the number takes.
  EXPECT_EQ(anim::framePathWithSuffix("head.exr", "_kd-0.7", 1), "head_kd-0.7.0001.exr");
  EXPECT_EQ(anim::framePathWithSuffix("head.####.exr", "_kd-0.7", 1), "head_kd-0.7.0001.exr");
  EXPECT_EQ(anim::framePathWithSuffix("out/head.%04d.png", "_kd-0.7", 12),
            "out/head_kd-0.7.0012.png");
  EXPECT_EQ(anim::framePathWithSuffix("head_###.exr", "_a-1", 5), "head_a-1_005.exr");
  EXPECT_EQ(anim::framePathWithSuffix("frame####.exr", "_a-1", 5), "frame_a-1.0005.exr");
  EXPECT_EQ(anim::framePathWithSuffix("take#1/head.exr", "", 2), "take#1/head.0002.exr");
}

TEST(ShotFrames, AFramesSeedDependsOnTheSeedAndTheFrameAlone) {
  EXPECT_EQ(anim::frameSeed(1, 7), anim::frameSeed(1, 7));
  std::set<uint32_t> seen;
  for (uint32_t s : {1u, 2u, 3u})
    for (int64_t f = 0; f < 100; ++f) seen.insert(anim::frameSeed(s, f));
  EXPECT_EQ(seen.size(), 300u);  // no two (seed, frame) pairs share a stream here
}

TEST(ShotFrames, AWarmUpIsTheFramesBeforeARunAndAPassIndexIsTheFramesAlone) {
  anim::Animation a;
  a.first = 5;
  a.last = 30;
  using F = std::vector<int64_t>;
  EXPECT_EQ(anim::warmupFrames(a, 10, 1, 2), (F{8, 9}));
  EXPECT_EQ(anim::warmupFrames(a, 11, 3, 2), (F{5, 8}));  // every step-th, as the range
  EXPECT_EQ(anim::warmupFrames(a, 6, 1, 4), (F{5}));      // none before the shot's first
  EXPECT_EQ(anim::warmupFrames(a, 5, 1, 4), (F{}));
  EXPECT_EQ(anim::warmupFrames(a, 10, 1, 0), (F{}));
  // 3 passes a frame: frame 5 holds passes 0-2, frame 7 passes 6-8, whichever range renders it.
  EXPECT_EQ(anim::shotPass(a, 5, 3, 0), 0);
  EXPECT_EQ(anim::shotPass(a, 7, 3, 2), 8);
  EXPECT_EQ(anim::shotPass(a, 6, 1, 0), 1);
}

TEST(GraphAnimation, AShotsMovieIsNamedForItsFramesWithoutTheNumber) {
  EXPECT_EQ(anim::moviePath("out/head.png", ""), "out/head.mp4");
  EXPECT_EQ(anim::moviePath("head.####.png", ""), "head.mp4");
  EXPECT_EQ(anim::moviePath("head_%04d.png", "0001-0024"), "head.0001-0024.mp4");
  EXPECT_EQ(anim::moviePath("frame####.png", ""), "frame.mp4");
  // Only the file name holds the number's place: a folder named take#1 stays.
  EXPECT_EQ(anim::moviePath("take#1/head.png", "0005-0009"), "take#1/head.0005-0009.mp4");
}

TEST(GraphAnimation, AShotSaysHowItReusesAndWhatIsWrongWithIt) {
  Diagnostics d;
  const Graph g = load(
      "animation:\n  frames: [1, 10]\n  reuse: {history: 8, warmup: 4}\n  tracks:\n"
      "    cam.azimuth: [[1, 0], [10, 90]]\n",
      d);
  ASSERT_TRUE(d.ok()) << d.str();
  EXPECT_EQ(g.animation->reuseHistory, 8);
  EXPECT_EQ(g.animation->reuseWarmup, 4);
  Diagnostics bad;
  load("animation:\n  frames: [1, 10]\n  reuse: {histroy: 8, warmup: -1}\n", bad);
  EXPECT_NE(bad.str().find("did you mean 'history'"), std::string::npos) << bad.str();
  EXPECT_NE(bad.str().find("'warmup' is a whole number from 0"), std::string::npos) << bad.str();
  EXPECT_NE(bad.str().find("shot.yaml:14:"), std::string::npos) << bad.str();
}
