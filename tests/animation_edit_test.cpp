// The editor's key commands on a graph's shot (graph/animation_edit.h through GraphEditor): a
// key set, replaced, moved, removed and re-interpolated gives the curve the test computes; what
// the file could not hold is refused with the graph unchanged; each command is one undo step
// (a slider drag on a keyed value one in all); keys written as maps stay maps; and the graph
// saves with only the animation's lines changed.
#include <gtest/gtest.h>

#include "anim/animation.h"
#include "graph/animation_edit.h"
#include "graph/graph_animation.h"
#include "graph/graph_editor.h"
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
    "  # the camera the shot moves\n"
    "  cam: {type: Camera, width: 16, height: 16, azimuth: 30, elevation: 20}\n"
    "  surf: {type: Surfaces, iso: [0.5]}\n"
    "  hit: {type: FirstHit, volume: ball, camera: cam, surfaces: surf}\n"
    "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
    "  comp: {type: Composite, layers: [{input: beauty.diffuse}, {input: beauty.specular}]}\n"
    "  out: {type: Output, image: comp, path: shot.exr}\n";

Graph load(const std::string& text) {
  Diagnostics d;
  Graph g = parseGraph(text, "shot.yaml", builtinRegistry(), d);
  EXPECT_TRUE(d.ok()) << d.str();
  return g;
}

// `node.param` of `g` at `frame`, as a render of that frame sets it.
double at(const Graph& g, const std::string& node, const std::string& param, int64_t frame) {
  Graph f = g;
  EXPECT_EQ(applyAnimationFrame(f, builtinRegistry(), frame), "");
  const Value& v = f.find(node)->param(param)->value;
  if (const auto* x = std::get_if<double>(&v)) return *x;
  return double(std::get<int64_t>(v));
}

std::vector<double> frames(const Graph& g, const std::string& target) {
  std::vector<double> out;
  for (const auto& k : trackKeys(g, target)) out.push_back(k.frame);
  return out;
}

}  // namespace

TEST(AnimationEdit, TheFirstKeyStartsAShotAndKeysInterpolateAsTheirFormulasSay) {
  GraphEditor e(load(kNodes), builtinRegistry());
  ASSERT_EQ(e.setKey("cam.azimuth", 10, "0"), "");
  ASSERT_TRUE(e.graph().animation);
  EXPECT_EQ(e.graph().animation->first, 1);  // Blender's default start, two seconds at 24 fps
  EXPECT_EQ(e.graph().animation->last, 48);
  EXPECT_EQ(e.graph().animation->fps, 24);
  ASSERT_EQ(e.setKey("cam.azimuth", 30, "90"), "");
  ASSERT_EQ(e.setKey("cam.azimuth", 20, "30"), "");  // between: the keys stay in frame order
  EXPECT_EQ(frames(e.graph(), "cam.azimuth"), (std::vector<double>{10, 20, 30}));
  // Before the first key and after the last the curve holds; at keys it is the key.
  EXPECT_DOUBLE_EQ(at(e.graph(), "cam", "azimuth", 1), 0);
  EXPECT_DOUBLE_EQ(at(e.graph(), "cam", "azimuth", 20), 30);
  EXPECT_DOUBLE_EQ(at(e.graph(), "cam", "azimuth", 48), 90);
  // Linear from 10: the midpoint of 0 and 30 at frame 15.
  ASSERT_EQ(e.setKeyInterpolation("cam.azimuth", 10, "linear", "none"), "");
  EXPECT_NEAR(at(e.graph(), "cam", "azimuth", 15), 15, 1e-9);
  // Constant holds the key's value up to the next key.
  ASSERT_EQ(e.setKeyInterpolation("cam.azimuth", 10, "constant", "none"), "");
  EXPECT_DOUBLE_EQ(at(e.graph(), "cam", "azimuth", 19), 0);
  EXPECT_EQ(trackKeys(e.graph(), "cam.azimuth")[0].interp, "constant");
  // An eased linear segment is symmetric about its middle: f(15 − t) + f(15 + t) = 30.
  ASSERT_EQ(e.setKeyInterpolation("cam.azimuth", 10, "linear", "in-out"), "");
  EXPECT_NEAR(at(e.graph(), "cam", "azimuth", 15), 15, 1e-9);
  EXPECT_NEAR(at(e.graph(), "cam", "azimuth", 12) + at(e.graph(), "cam", "azimuth", 18), 30, 1e-9);
  EXPECT_LT(at(e.graph(), "cam", "azimuth", 12), 6);  // slower than linear's 6 at the start
  // A new value on a key's frame replaces the value and keeps the interpolation.
  ASSERT_EQ(e.setKey("cam.azimuth", 10, "10"), "");
  EXPECT_EQ(trackKeys(e.graph(), "cam.azimuth")[0].interp, "linear");
  EXPECT_NEAR(at(e.graph(), "cam", "azimuth", 15), 20, 1e-9);
}

TEST(AnimationEdit, MovedAndRemovedKeysAndWhatIsRefused) {
  GraphEditor e(load(kNodes), builtinRegistry());
  ASSERT_EQ(e.setKey("cam.elevation", 1, "0"), "");
  ASSERT_EQ(e.setKey("cam.elevation", 10, "80"), "");
  ASSERT_EQ(e.setKey("cam.elevation", 20, "80"), "");
  ASSERT_EQ(e.setKey("cam.elevation", 30, "0"), "");
  const Graph before = e.graph();
  const int revision = e.revision();
  // Catmull-Rom through 0, 80, 80, 0 rises to 80 + (4 + 4)·10/8 = 90 between frames 10 and
  // 20 (Hermite: the midpoint is the keys' mean plus (m₁ − m₂)·h/8 with slopes ±80/20 per
  // frame): past the elevation's declared 89.9, so the key is refused and nothing changes.
  const std::string why = e.setKeyInterpolation("cam.elevation", 10, "catmull-rom", "none");
  EXPECT_NE(why.find("89.9"), std::string::npos) << why;
  EXPECT_EQ(e.revision(), revision);
  EXPECT_EQ(e.graph().animation->yaml, before.animation->yaml);
  // A value outside the range at a key, a value that is not a number, a target that is none.
  EXPECT_NE(e.setKey("cam.elevation", 40, "95"), "");
  EXPECT_NE(e.setKey("cam.elevation", 40, "[1, 2"), "");
  EXPECT_NE(e.setKey("cam.nothing", 40, "1"), "");
  EXPECT_NE(e.setKey("cam.projection", 40, "1"), "");
  EXPECT_EQ(e.revision(), revision);
  // A move keeps value and interpolation, re-sorts, and never lands on another key.
  EXPECT_NE(e.moveKey("cam.elevation", 10, 20), "");
  ASSERT_EQ(e.moveKey("cam.elevation", 10, 25), "");
  EXPECT_EQ(frames(e.graph(), "cam.elevation"), (std::vector<double>{1, 20, 25, 30}));
  EXPECT_DOUBLE_EQ(at(e.graph(), "cam", "elevation", 25), 80);
  EXPECT_NE(e.moveKey("cam.elevation", 11, 12), "");  // no key there
  ASSERT_EQ(e.removeKey("cam.elevation", 25), "");
  EXPECT_EQ(frames(e.graph(), "cam.elevation"), (std::vector<double>{1, 20, 30}));
  for (int64_t f : {1, 20, 30}) ASSERT_EQ(e.removeKey("cam.elevation", f), "");
  EXPECT_TRUE(trackNames(e.graph()).empty());                  // the track went with its last key
  EXPECT_DOUBLE_EQ(at(e.graph(), "cam", "elevation", 5), 20);  // the node's own value again
}

TEST(AnimationEdit, EachCommandIsOneUndoStepAndASliderDragOnAKeyIsOne) {
  GraphEditor e(load(kNodes), builtinRegistry());
  ASSERT_EQ(e.setKey("cam.azimuth", 1, "0"), "");
  e.sealStep();
  ASSERT_EQ(e.setKey("cam.azimuth", 24, "10"), "");
  for (int v = 11; v <= 40; ++v) ASSERT_EQ(e.setKey("cam.azimuth", 24, std::to_string(v)), "");
  e.sealStep();
  EXPECT_DOUBLE_EQ(at(e.graph(), "cam", "azimuth", 24), 40);
  ASSERT_TRUE(e.undo());  // the whole drag
  EXPECT_EQ(frames(e.graph(), "cam.azimuth"), (std::vector<double>{1}));
  ASSERT_TRUE(e.undo());
  EXPECT_FALSE(e.graph().animation);  // as loaded: a still
  ASSERT_TRUE(e.redo());
  ASSERT_TRUE(e.redo());
  EXPECT_DOUBLE_EQ(at(e.graph(), "cam", "azimuth", 24), 40);
}

TEST(AnimationEdit, AKeyWrittenAsAMapStaysAMapWithItsEase) {
  GraphEditor e(load(kNodes + "animation:\n"
                              "  frames: [1, 24]\n"
                              "  tracks:\n"
                              "    cam.azimuth:\n"
                              "      - [1, 0]\n"
                              "      - {frame: 24, value: 90, ease: in}\n"),
                builtinRegistry());
  ASSERT_EQ(e.setKey("cam.azimuth", 24, "60"), "");
  const std::string yaml = e.graph().animation->yaml;
  EXPECT_NE(yaml.find("frame: 24"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("ease: in"), std::string::npos) << yaml;
  EXPECT_DOUBLE_EQ(at(e.graph(), "cam", "azimuth", 24), 60);
}

TEST(AnimationEdit, LinkAttributesAndPosesFindTheirTrackWhateverItsName) {
  GraphEditor e(load(kNodes + "animation:\n"
                              "  frames: [1, 24]\n"
                              "  tracks:\n"
                              "    comp.layers[beauty.specular].gain: [[1, 0], [24, 1]]\n"),
                builtinRegistry());
  GraphEditor::Target layer;
  layer.node = "comp";
  layer.input = "layers";
  layer.link = 1;
  layer.attr = "gain";
  EXPECT_EQ(e.trackFor(layer), "comp.layers[beauty.specular].gain");
  layer.link = 0;
  EXPECT_EQ(e.trackFor(layer), "");
  GraphEditor::Target param;
  param.node = "cam";
  param.param = "azimuth";
  EXPECT_EQ(e.trackFor(param), "");
  // A pose key sets the whole pose; a track of one of its values alongside is refused.
  ASSERT_EQ(e.setPoseKey("cam", 1, {{"azimuth", "30"}, {"elevation", "20"}, {"distance", "2"}}),
            "");
  ASSERT_EQ(e.setPoseKey("cam", 24, {{"azimuth", "120"}, {"elevation", "20"}, {"distance", "2"}}),
            "");
  EXPECT_EQ(frames(e.graph(), "cam.pose"), (std::vector<double>{1, 24}));
  EXPECT_NEAR(at(e.graph(), "cam", "azimuth", 24), 120, 1e-9);
  EXPECT_NE(e.setKey("cam.azimuth", 5, "40"), "");
  ASSERT_EQ(e.moveKey("cam.pose", 24, 12), "");
  EXPECT_NEAR(at(e.graph(), "cam", "azimuth", 12), 120, 1e-9);
}

TEST(AnimationEdit, SavingChangesOnlyTheAnimationsLines) {
  const std::string text = kNodes +
                           "animation:\n"
                           "  frames: [1, 24]\n"
                           "  tracks:\n"
                           "    # the orbit\n"
                           "    cam.azimuth: [[1, 0], [24, 90]]\n"
                           "    cam.elevation:\n"
                           "      - [1, 20]\n"
                           "      - [24, 40]\n";
  GraphEditor e(load(text), builtinRegistry());
  ASSERT_EQ(e.setKey("cam.elevation", 12, "35"), "");
  ASSERT_EQ(e.setKey("comp.layers[beauty.specular].gain", 1, "0.5"), "");
  const TextSave saved = saveGraphText(e.graph(), builtinRegistry(), text);
  ASSERT_TRUE(saved.preserved) << saved.why;
  const std::string expected = kNodes +
                               "animation:\n"
                               "  frames: [1, 24]\n"
                               "  tracks:\n"
                               "    # the orbit\n"
                               "    cam.azimuth: [[1, 0], [24, 90]]\n"
                               "    cam.elevation:\n"
                               "      - [1, 20]\n"
                               "      - [12, 35]\n"
                               "      - [24, 40]\n"
                               "    comp.layers[beauty.specular].gain: [[1, 0.5]]\n";
  EXPECT_EQ(saved.text, expected);
  // The shot range, then a still that gains its first key: a section at the end.
  ASSERT_EQ(e.setShotFrames(1, 96, 30), "");
  const TextSave s1 = saveGraphText(e.graph(), builtinRegistry(), text);
  ASSERT_TRUE(s1.preserved) << s1.why;
  EXPECT_NE(s1.text.find("  frames: [1, 96]\n"), std::string::npos) << s1.text;
  EXPECT_NE(s1.text.find("\n  fps: 30"), std::string::npos) << s1.text;
  GraphEditor still(load(kNodes), builtinRegistry());
  ASSERT_EQ(still.setKey("cam.azimuth", 1, "45"), "");
  const TextSave s2 = saveGraphText(still.graph(), builtinRegistry(), kNodes);
  ASSERT_TRUE(s2.preserved) << s2.why;
  EXPECT_EQ(s2.text.substr(0, kNodes.size()), kNodes);
  const Graph back = load(s2.text);
  ASSERT_TRUE(back.animation);
  EXPECT_DOUBLE_EQ(at(back, "cam", "azimuth", 10), 45);
}

TEST(AnimationEdit, RemovingTheLastTrackKeepsTheRestOfTheFile) {
  // A block `tracks:` whose one track loses its last key: the section says so in place (the
  // comment above the tracks and every node line untouched), not a whole file written anew.
  const std::string text = kNodes +
                           "animation:\n"
                           "  frames: [1, 24]\n"
                           "  # the orbit\n"
                           "  tracks:\n"
                           "    cam.azimuth: [[1, 0]]\n";
  GraphEditor e(load(text), builtinRegistry());
  ASSERT_EQ(e.removeKey("cam.azimuth", 1), "");
  const TextSave saved = saveGraphText(e.graph(), builtinRegistry(), text);
  ASSERT_TRUE(saved.preserved) << saved.why;
  EXPECT_EQ(saved.text.substr(0, kNodes.size()), kNodes);
  EXPECT_NE(saved.text.find("  # the orbit\n"), std::string::npos) << saved.text;
  EXPECT_EQ(saved.text.find("cam.azimuth"), std::string::npos) << saved.text;
  EXPECT_NE(saved.text.find("\n  tracks: {}\n"), std::string::npos) << saved.text;
  const Graph back = load(saved.text);
  EXPECT_DOUBLE_EQ(at(back, "cam", "azimuth", 10), 30);
}

TEST(AnimationEdit, AWholeNumberTrackRoundsBetweenItsKeys) {
  // A bezier between 16 and 33 passes 23.09 at frame 5: an image width takes whole numbers, so
  // the frame gets 23 (Blender rounds integer properties the same way), not an error.
  GraphEditor e(load(kNodes), builtinRegistry());
  ASSERT_EQ(e.setKey("cam.width", 1, "16"), "");
  ASSERT_EQ(e.setKey("cam.width", 10, "33"), "");
  Graph f = e.graph();
  ASSERT_EQ(applyAnimationFrame(f, builtinRegistry(), 5), "");
  const Value& v = f.find("cam")->param("width")->value;
  ASSERT_TRUE(std::holds_alternative<int64_t>(v));
  const anim::Curve c({{1, 16}, {10, 33}});
  EXPECT_EQ(std::get<int64_t>(v), std::llround(c.at(5)));
}

TEST(AnimationEdit, AKeyOnAFractionalFrameIsTheKeyOfItsNearestWholeFrame) {
  // The file may key frame 12.5; the timeline shows it on 13 and edits it there.
  GraphEditor e(load(kNodes + "animation:\n"
                              "  frames: [1, 24]\n"
                              "  tracks:\n"
                              "    cam.azimuth: [[1, 0], [12.5, 40], [24, 90]]\n"),
                builtinRegistry());
  ASSERT_EQ(e.setKeyInterpolation("cam.azimuth", 13, "linear", "none"), "");
  ASSERT_EQ(e.moveKey("cam.azimuth", 13, 15), "");
  EXPECT_EQ(frames(e.graph(), "cam.azimuth"), (std::vector<double>{1, 15, 24}));
  ASSERT_EQ(e.removeKey("cam.azimuth", 15), "");
  EXPECT_EQ(frames(e.graph(), "cam.azimuth"), (std::vector<double>{1, 24}));
}
