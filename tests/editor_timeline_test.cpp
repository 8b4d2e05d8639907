// The editor's timeline through script mode, as a user drives it: scrubbing the ruler sets the
// frame whose values the viewport renders and the inspector shows; the key button beside a
// value keys it there (a first key animates it); a keyed value's slider sets its key; keys move
// by drag, take an interpolation from their menu and go with Delete; Ctrl+Z undoes each; play
// advances the frame; and the saved graph differs from the file in the animation's lines only.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "anim/animation.h"
#include "graph/animation_edit.h"
#include "graph/graph_animation.h"
#include "io/image_io.h"
#include "nodes.h"
#include "support/editor_session.h"
#include "support/test_support.h"

using namespace strata;

namespace {

// The sphere scene with a shot: the diffuse layer fades in linearly over frames 1-48.
std::string shotGraph() {
  return std::string(test::kSphereGraph) +
         "animation:\n"
         "  frames: [1, 48]\n"
         "  tracks:\n"
         "    # the diffuse layer fades in\n"
         "    comp.layers[beauty.diffuse].gain: [[1, 0, linear], [48, 1]]\n";
}

double meanOf(const std::string& png) {
  const io::Image img = io::readImage(png);
  double s = 0;
  for (float v : img.pixels) s += v;
  return s / double(img.pixels.size());
}

// `node.param` (or a layer's gain) of `g` as frame `frame` sets it.
Graph atFrame(Graph g, int64_t frame) {
  EXPECT_EQ(applyAnimationFrame(g, builtinRegistry(), frame), "");
  return g;
}

double layerGain(const Graph& g, int i) {
  for (const auto& a : g.find("comp")->input("layers")->links[size_t(i)].attrs)
    if (a.name == "gain") {
      if (auto d = std::get_if<double>(&a.value)) return *d;
      if (auto n = std::get_if<int64_t>(&a.value)) return double(*n);
    }
  return 1;
}

std::vector<double> keyFrames(const Graph& g, const std::string& track) {
  std::vector<double> out;
  for (const auto& k : trackKeys(g, track)) out.push_back(k.frame);
  return out;
}

// The text's lines that are not the animation section's (everything before `animation:`).
std::string beforeAnimation(const std::string& text) {
  return text.substr(0, text.find("\nanimation:"));
}

}  // namespace

TEST(Editor, TimelineScrubsKeysAndSavesOnlyTheAnimation) {
  test::EditorSession s(shotGraph());
  std::string log;
  // Frame 1 (gain 0: the sphere without its diffuse light), then the last frame (gain 1).
  // Then the middle of the ruler — frame 1 + 47/2, rounded: 25 (24.5 rounds away from zero) —
  // where the gain's key button keys the value the fade has there, and the azimuth's first
  // key animates it; the azimuth key then moves to 40 by dragging it on its row.
  const std::string script =
      "settle\n"
      "screenshot " +
      s.dir.file("first.png") +
      " viewport.image\n"
      "key end\n"
      "settle\n"
      "screenshot " +
      s.dir.file("last.png") +
      " viewport.image\n"
      "click node:comp\n"
      "wait 3\n"
      "click timeline.ruler@0.5,0.5\n"
      "wait 2\n"
      "click key:comp.layers.0.gain\n"
      "wait 2\n"
      "click node:cam\n"
      "wait 3\n"
      "click key:cam.azimuth\n"
      "wait 3\n"
      "drag timeline.key:cam.azimuth:25 timeline.ruler@0.8298,0.5\n"
      "wait 2\n"
      // The menu of the moved key: linear; and the fade's middle key goes with Delete.
      "click timeline.key:cam.azimuth:40 right\n"
      "wait 2\n"
      "click menu:interp.linear\n"
      "wait 2\n"
      "click timeline.key:comp.layers[beauty.diffuse].gain:25\n"
      "wait 1\n"
      "key delete\n"
      "wait 2\n"
      "key ctrl+z\n"
      "wait 2\n"
      "key ctrl+s\n"
      "wait 2\n";
  ASSERT_EQ(s.edit(script, &log), 0) << log;
  // The render follows the frame: the fade's end is brighter than its start.
  EXPECT_GT(meanOf(s.dir.file("last.png")), meanOf(s.dir.file("first.png")) + 0.02) << log;

  const std::string saved = test::readFile(s.graph);
  EXPECT_EQ(beforeAnimation(saved), beforeAnimation(shotGraph())) << saved;
  EXPECT_NE(saved.find("    # the diffuse layer fades in\n"), std::string::npos) << saved;
  const Graph g = test::loadSavedGraph(s.graph);
  // The fade kept its two keys and gained the one at 25 (Delete, then undo), with the value
  // the linear fade has there: (25 − 1)/47.
  const std::string fade = "comp.layers[beauty.diffuse].gain";
  ASSERT_EQ(keyFrames(g, fade), (std::vector<double>{1, 25, 48})) << saved;
  EXPECT_NEAR(layerGain(atFrame(g, 25), 0), 24.0 / 47.0, 1e-6);
  // The azimuth: one key, the camera's own 30, moved from 25 to 40, linear.
  ASSERT_EQ(keyFrames(g, "cam.azimuth"), (std::vector<double>{40})) << saved << log;
  EXPECT_EQ(trackKeys(g, "cam.azimuth")[0].interp, "linear");
  const Graph at40 = atFrame(g, 40);
  const Value& az = at40.find("cam")->param("azimuth")->value;
  EXPECT_DOUBLE_EQ(
      std::holds_alternative<double>(az) ? std::get<double>(az) : double(std::get<int64_t>(az)),
      30);
}

TEST(Editor, TimelinePlaysAndAKeyedSliderSetsItsKey) {
  test::EditorSession s(shotGraph());
  std::string log;
  // Play for a few UI frames, pause (the log says where), then drag the keyed gain's slider
  // on frame 48: its key there takes the value, one undo step for the whole drag.
  const std::string script =
      "settle\n"
      "key space\n"
      "wait 6\n"
      "key space\n"
      "wait 2\n"
      "key end\n"
      "click node:comp\n"
      "wait 3\n"
      "drag comp.layers.0.gain@0.9,0.5 comp.layers.0.gain@0.5,0.5\n"
      "wait 2\n"
      "key ctrl+s\n"
      "wait 2\n";
  ASSERT_EQ(s.edit(script, &log), 0) << log;
  const size_t at = log.find("paused at frame ");
  ASSERT_NE(at, std::string::npos) << log;
  const int paused = std::stoi(log.substr(at + 16));
  EXPECT_GT(paused, 1) << log;
  EXPECT_LE(paused, 12) << log;  // at most a frame per UI frame
  const Graph g = test::loadSavedGraph(s.graph);
  const std::string fade = "comp.layers[beauty.diffuse].gain";
  ASSERT_EQ(keyFrames(g, fade), (std::vector<double>{1, 48})) << test::readFile(s.graph);
  const double end = layerGain(atFrame(g, 48), 0);
  EXPECT_GT(end, 1.6) << "the slider was dragged to the middle of its 0-4 range";
  EXPECT_LT(end, 2.2);
  // Another drag, then one Ctrl+Z: the key is back at that value exactly, so the drag's many
  // steps were one.
  ASSERT_EQ(s.edit("settle\nkey end\nclick node:comp\nwait 3\n"
                   "drag comp.layers.0.gain@0.5,0.5 comp.layers.0.gain@0.8,0.5\nwait 2\n"
                   "key ctrl+z\nwait 2\nkey ctrl+s\nwait 2\n",
                   &log),
            0)
      << log;
  EXPECT_NE(log.find("undo"), std::string::npos) << log;  // there was an edit to undo
  EXPECT_DOUBLE_EQ(layerGain(atFrame(test::loadSavedGraph(s.graph), 48), 0), end) << log;
  EXPECT_DOUBLE_EQ(layerGain(atFrame(g, 1), 0), 0);  // the first key as it was
}
