// strata edit in a real window (Xvfb in CI): scripts play mouse and keyboard input through
// ImGui — drags from pin to pin, slider drags, key chords — and the tests read what a user
// would get: the saved YAML, the screenshot, the exit status, the log.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "graph/graph_yaml.h"
#include "graph/param_view.h"
#include "io/image_io.h"
#include "nodes.h"
#include "support/editor_session.h"
#include "support/test_support.h"
#include "support/volume_fixtures.h"

using namespace strata;

namespace {

// The sphere scene, small and cheap: the viewport settles in a few frames on llvmpipe.
const char* kGraph = test::kSphereGraph;

std::string read(const std::string& path) {
  return test::readFile(path);
}
Graph loadSaved(const std::string& path) {
  return test::loadSavedGraph(path);
}

// Gain of link `i` of comp.layers as saved (1 when not written).
double gain(const Graph& g, int i) {
  const NodeSpec* comp = g.find("comp");
  if (!comp || !comp->input("layers") || int(comp->input("layers")->links.size()) <= i) return -1;
  for (const auto& a : comp->input("layers")->links[i].attrs)
    if (a.name == "gain") {
      if (auto d = std::get_if<double>(&a.value)) return *d;
      if (auto n = std::get_if<int64_t>(&a.value)) return double(*n);
    }
  return 1;
}

struct Session : test::EditorSession {
  Session(const char* text = kGraph) : EditorSession(text) {}
};

// Opens the layer's gain widget in the inspector: select the composite first.
const char* kSelectComp = "settle\nclick node:comp\nwait 3\n";

}  // namespace

TEST(Editor, DragsLinksFromPinToPinAndRefusesIncompatibleOnes) {
  Session s;
  std::string log;
  ASSERT_EQ(s.edit("settle\n"
                   "click canvas@0.45,0.85 right\n"
                   "click menu:add.AmbientOcclusion\n"
                   "drag out:hit.hit in:ambientocclusion.hit\n"
                   "drag out:ambientocclusion.ao body:comp\n"
                   "drag out:cam.camera in:ambientocclusion.hit\n"
                   "settle\n"
                   "key ctrl+s\n",
                   &log),
            0)
      << log;
  const Graph g = loadSaved(s.graph);
  const NodeSpec* ao = g.find("ambientocclusion");
  ASSERT_NE(ao, nullptr) << read(s.graph);
  EXPECT_EQ(ao->type, "AmbientOcclusion");
  ASSERT_NE(ao->input("hit"), nullptr);
  EXPECT_EQ(ao->input("hit")->links.front().from.node, "hit");
  const auto& layers = g.find("comp")->input("layers")->links;
  ASSERT_EQ(layers.size(), 3u) << read(s.graph);
  EXPECT_EQ(layers[2].from.text(), "ambientocclusion.ao");
  // The camera → hit drag was refused, with the reason, and changed nothing.
  EXPECT_NE(log.find("cannot link cam.camera -> ambientocclusion.hit: 'hit' takes Hit, not Camera"),
            std::string::npos)
      << log;
  // The new node's place on the canvas is saved in the editor block, which batch ignores.
  EXPECT_TRUE(std::any_of(g.editor.begin(), g.editor.end(),
                          [](const EditorPosition& p) { return p.node == "ambientocclusion"; }));
  std::string out;
  EXPECT_EQ(test::runStrata("validate " + s.graph, &out), 0) << out;
}

TEST(Editor, GainSliderDragThenUndoAndRedo) {
  Session s;
  std::string log;
  const std::string drag = std::string(kSelectComp) +
                           "drag comp.layers.0.gain@0.2,0.5 comp.layers.0.gain@0.75,0.5\n"
                           "settle\n";
  // Drag, save: the gain moved to about 3 (0.75 of the slider's 0..4).
  ASSERT_EQ(s.edit(drag + "key ctrl+s\n", &log), 0) << log;
  const double moved = gain(loadSaved(s.graph), 0);
  EXPECT_GT(moved, 2.5);
  EXPECT_LT(moved, 3.5);
  // Drag again, undo it: the file holds the gain from before this drag.
  test::writeText(s.graph, kGraph);
  ASSERT_EQ(s.edit(drag + "key ctrl+z\nsettle\nkey ctrl+s\n", &log), 0) << log;
  EXPECT_DOUBLE_EQ(gain(loadSaved(s.graph), 0), 0.5) << read(s.graph);
  // Undo then redo: the dragged value is back.
  test::writeText(s.graph, kGraph);
  ASSERT_EQ(s.edit(drag + "key ctrl+z\nkey ctrl+shift+z\nsettle\nkey ctrl+s\n", &log), 0) << log;
  EXPECT_NEAR(gain(loadSaved(s.graph), 0), moved, 0.2);
}

TEST(Editor, MovingAGainRerunsOnlyTheComposite) {
  Session s;
  std::string log;
  // No refinement (--max-passes 1), so the only work after the drag is the edit's.
  EXPECT_EQ(s.edit(std::string(kSelectComp) +
                       "settle\ndrag comp.layers.0.gain@0.2,0.5 comp.layers.0.gain@0.75,0.5\n"
                       "settle\nexpect-ran comp\n",
                   &log, "--max-passes 1"),
            0)
      << log;
  // And the check can fail: orbiting the camera re-runs everything downstream of it.
  EXPECT_EQ(s.edit("settle\ndrag viewport.image@0.5,0.5 viewport.image@0.6,0.5\nsettle\n"
                   "expect-ran comp\n",
                   &log, "--max-passes 1"),
            1);
  EXPECT_NE(log.find("expected the last update to run comp, it ran cam hit beauty comp"),
            std::string::npos)
      << log;
}

TEST(Editor, QuittingWithUnsavedChangesAsks) {
  const std::string edit = std::string(kSelectComp) +
                           "drag comp.layers.0.gain@0.2,0.5 comp.layers.0.gain@0.75,0.5\n"
                           "key ctrl+q\n";
  {
    Session s;
    std::string log;
    // Discard: the editor quits (the rest of the script never runs) and the file is as it was.
    ASSERT_EQ(s.edit(edit + "click button:unsaved.discard\nwait 30\nkey ctrl+s\n", &log), 0) << log;
    EXPECT_EQ(read(s.graph), kGraph);
    EXPECT_EQ(log.find("saved"), std::string::npos) << log;
  }
  {
    Session s;
    std::string log;
    ASSERT_EQ(s.edit(edit + "click button:unsaved.save\n", &log), 0) << log;
    EXPECT_GT(gain(loadSaved(s.graph), 0), 2.5);
  }
  {
    Session s;
    std::string log;
    // Cancel: still running, so the later Ctrl+S saves.
    ASSERT_EQ(s.edit(edit + "click button:unsaved.cancel\nkey ctrl+s\n", &log), 0) << log;
    EXPECT_GT(gain(loadSaved(s.graph), 0), 2.5);
  }
}

TEST(Editor, CrashLeavesRecoveryThatTheNextStartOffers) {
  Session s;
  std::string log;
  const std::string recovery = s.dir.file(".ed.yaml.recovery");
  // Edits, a recovery write (every frame with --recovery-seconds 0), then a crash.
  EXPECT_EQ(s.edit(std::string(kSelectComp) +
                       "drag comp.layers.0.gain@0.2,0.5 comp.layers.0.gain@0.75,0.5\n"
                       "wait 5\ncrash\n",
                   &log, "--recovery-seconds 0"),
            3)
      << log;
  EXPECT_EQ(read(s.graph), kGraph);
  ASSERT_TRUE(std::filesystem::exists(recovery)) << log;
  // The next start offers the edits back; restoring and saving keeps them.
  ASSERT_EQ(s.edit("click button:recovery.restore\nsettle\nkey ctrl+s\n", &log), 0) << log;
  EXPECT_GT(gain(loadSaved(s.graph), 0), 2.5) << log;
  EXPECT_FALSE(std::filesystem::exists(recovery));
  // A clean exit removes it: nothing is offered next time.
  EXPECT_EQ(s.edit("click button:recovery.restore\n", &log), 1);
  EXPECT_NE(log.find("nothing called 'button:recovery.restore'"), std::string::npos) << log;
}

TEST(Editor, ErrorsShowOnTheirNodesWhileTheRestRenders) {
  // A missing volume file, a link the compiler rejects and a shader that does not compile;
  // the sphere branch still renders into the viewport.
  Session s((std::string(kGraph) +
             "  head: {type: Volume, path: missing/head.nii.gz}\n"
             "  hit2: {type: FirstHit, volume: head, camera: cam, surfaces: surf}\n"
             "  comp2: {type: Composite, layers: [hit2.mask]}\n"
             "  ao2: {type: AmbientOcclusion, hit: cam}\n"
             "  ao: {type: AmbientOcclusion, hit: hit, rays: 4, steps: 2}\n"
             "  out2: {type: Output, image: comp2, path: bad.exr, layers: [ao]}\n"
             "  out3: {type: Output, image: comp, path: bad3.exr, layers: [ao2]}\n")
                .c_str());
  const std::string shaders = s.dir.file("shaders");
  std::filesystem::copy(STRATA_SOURCE_DIR "/shaders", shaders,
                        std::filesystem::copy_options::recursive);
  test::writeText(shaders + "/ambient_occlusion.comp", "void main() { this is not glsl; }\n");
  const std::string shot = s.dir.file("view.png");
  std::string log;
  ASSERT_EQ(s.edit("settle\nwait 3\nscreenshot " + shot +
                       " viewport.image\nclick node:ao\n"
                       "settle\nwait 2\n",
                   &log, "", "env STRATA_SHADER_DIR=" + shaders),
            0)
      << log;
  EXPECT_NE(log.find("head: "), std::string::npos) << log;
  EXPECT_NE(log.find("missing/head.nii.gz"), std::string::npos) << log;
  EXPECT_NE(log.find("ao2: "), std::string::npos) << log;
  EXPECT_NE(log.find("expects Hit, but 'cam' is Camera"), std::string::npos) << log;
  EXPECT_NE(log.find("ambient_occlusion.comp"), std::string::npos) << log;
  // The sphere branch still renders: the viewport shows the first Output's composite.
  const io::Image img = io::readImage(shot);
  double lo = 1, hi = 0;
  for (float v : img.pixels) lo = std::min<double>(lo, v), hi = std::max<double>(hi, v);
  EXPECT_GT(hi - lo, 0.3) << "the sphere branch should still render";
}

TEST(Editor, BoxSelectDeleteMoveAndDropToAdd) {
  Session s;
  std::string log;
  ASSERT_EQ(s.edit("settle\n"
                   // Drop a link from hit on empty canvas: the menu offers what takes a Hit.
                   "drag out:hit.hit canvas@0.5,0.85\n"
                   "click menu:fit.AmbientOcclusion.hit\n"
                   // Move the camera node by its title bar.
                   "drag node:cam node:cam+0,60\n"
                   // Box-select the Output node (from empty canvas above it) and delete it.
                   "drag node:out+0,-50 body:out@0.6,0.9\n"
                   "key delete\n"
                   // Click a link (the specular layer's) and delete it.
                   "click link:comp.layers.1\n"
                   "key delete\n"
                   "settle\n"
                   "key ctrl+s\n",
                   &log),
            0)
      << log;
  const Graph g = loadSaved(s.graph);
  EXPECT_EQ(g.find("out"), nullptr) << read(s.graph);
  // One node went by the box, one link by its click: the box caught only the Output.
  EXPECT_NE(log.find("deleted 1 node(s), 0 link(s)"), std::string::npos) << log;
  EXPECT_NE(log.find("deleted 0 node(s), 1 link(s)"), std::string::npos) << log;
  ASSERT_EQ(g.find("comp")->input("layers")->links.size(), 1u) << read(s.graph);
  EXPECT_EQ(g.find("comp")->input("layers")->links[0].from.text(), "beauty.diffuse");
  const NodeSpec* ao = g.find("ambientocclusion");
  ASSERT_NE(ao, nullptr) << read(s.graph);
  EXPECT_EQ(ao->input("hit")->links.front().from.text(), "hit.hit");
  const Graph before = [] {
    Diagnostics d;
    return parseGraph(kGraph, "ed.yaml", builtinRegistry(), d);
  }();
  double camY = 0;
  for (const auto& p : g.editor)
    if (p.node == "cam") camY = p.xy[1];
  // The file had no positions; the layout put cam in the first column, third row (y 240).
  EXPECT_GT(camY, 250) << read(s.graph);
}

TEST(Editor, ScriptMistakesNameTheLine) {
  Session s;
  std::string log;
  EXPECT_EQ(s.edit("settle\nclik node:comp\n", &log), 1);
  EXPECT_NE(log.find("script.txt:2: unknown command 'clik' — did you mean 'click'?"),
            std::string::npos)
      << log;
  EXPECT_EQ(s.edit("settle\nclick node:nope\n", &log), 1);
  EXPECT_NE(log.find("script.txt:2: nothing called 'node:nope' is on screen"), std::string::npos)
      << log;
  EXPECT_NE(log.find("node:comp"), std::string::npos) << log;  // what is there instead
  EXPECT_EQ(read(s.graph), kGraph);
}

TEST(Editor, WithoutADisplayItSaysHowToGetOne) {
  Session s;
  std::string out;
  EXPECT_EQ(test::runStrataWith("env -u DISPLAY -u WAYLAND_DISPLAY", "edit " + s.graph, &out), 2);
  EXPECT_NE(out.find("xvfb-run"), std::string::npos) << out;
}

TEST(Editor, SavingKeepsTheUsersText) {
  // Comments, key order (inputs first), spacing: what a hand-written graph has.
  std::string text = std::string("# my sphere, by hand\n") + kGraph;
  text.replace(text.find("  cam: {type: Camera,"), 21, "  # the view\n  cam:   {type: Camera,");
  text.replace(
      text.find("  hit: {type: FirstHit, volume: ball, camera: cam, surfaces: surf}"), 66,
      "  hit: {surfaces: surf, camera: cam, volume: ball, type: FirstHit}  # first surface");
  Session s(text.c_str());
  std::string log;
  // Saving without an edit writes the file exactly as it was.
  ASSERT_EQ(s.edit("settle\nkey ctrl+s\n", &log), 0) << log;
  EXPECT_EQ(read(s.graph), text);
  // A gain drag changes its line, and only that one.
  ASSERT_EQ(s.edit(std::string(kSelectComp) +
                       "drag comp.layers.0.gain@0.2,0.5 comp.layers.0.gain@0.75,0.5\nsettle\n"
                       "key ctrl+s\n",
                   &log),
            0)
      << log;
  const std::string saved = read(s.graph);
  const size_t at = text.find("      - {input: beauty.diffuse, gain: 0.5}\n");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(saved.substr(0, at), text.substr(0, at));
  const size_t next = text.find('\n', at) + 1;
  const size_t savedNext = saved.find('\n', at) + 1;
  EXPECT_EQ(saved.substr(savedNext), text.substr(next));
  EXPECT_EQ(saved.substr(at, 37), "      - {input: beauty.diffuse, gain:");
  EXPECT_GT(gain(loadSaved(s.graph), 0), 2.5);
}

TEST(Editor, AStepOutOfViewFailsWithItsLineAndWhatIsVisible) {
  // graphs/layered.yaml with a sixth layer: its row lies below the inspector's visible part.
  std::ifstream in(STRATA_SOURCE_DIR "/graphs/layered.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text.replace(text.find("      - {input: white, gain: 0.6}\n"), 34,
               "      - {input: white, gain: 0.6}\n      - {input: beauty.specular, gain: 0.3}\n");
  text.replace(text.find("width: 512, height: 512"), 23, "width: 48, height: 48");
  Session s(text.c_str());
  const std::string drag = "drag comp.layers.5.gain@0.2,0.5 comp.layers.5.gain@0.6,0.5\n";
  std::string log;
  EXPECT_EQ(
      s.edit("settle\nclick node:comp\nwait 3\n" + drag + "key ctrl+s\n", &log, "--max-passes 1"),
      1);
  EXPECT_NE(log.find("script.txt:4: 'comp.layers.5.gain@0.2,0.5' is scrolled or clipped out of "
                     "view"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("visible: comp.layers.0.gain"), std::string::npos) << log;
  EXPECT_EQ(read(s.graph), text);  // nothing was dragged, nothing saved
  // Scrolled into view, the same drag moves that gain, and the save changes that line alone.
  ASSERT_EQ(s.edit("settle\nclick node:comp\nwait 3\nscroll inspector -10\nwait 3\n" + drag +
                       "settle\nkey ctrl+s\n",
                   &log, "--max-passes 1"),
            0)
      << log;
  const std::string saved = read(s.graph);
  const std::string old = "      - {input: beauty.specular, gain: 0.3}\n";
  const size_t at = text.find(old);
  EXPECT_EQ(saved.substr(0, at), text.substr(0, at));
  EXPECT_EQ(saved.substr(saved.find('\n', at)), text.substr(at + old.size() - 1));
  EXPECT_GT(gain(loadSaved(s.graph), 5), 1.0);
}

TEST(Editor, ThePathPickerChoosesADicomFolder) {
  Session s;
  // A DICOM series beside the graph, in a folder of its own.
  std::filesystem::create_directories(s.dir.path() / "ct");
  for (int z = 0; z < 3; ++z) {
    test::DicomSlice slice;
    slice.instance = z + 1;
    slice.position = {0, 0, double(z)};
    slice.pixels.assign(size_t(slice.rows) * slice.cols, int16_t(100 * z));
    test::writeBytes(s.dir.file("ct/IM" + std::to_string(z)), slice.bytes());
  }
  std::string log;
  ASSERT_EQ(s.edit("settle\nclick node:ball\nwait 3\nclick ball.path.browse\nwait 3\n"
                   "click browser.entry.ct/\nwait 3\nclick button:browser.folder\nwait 3\n"
                   "key ctrl+s\n",
                   &log),
            0)
      << log;
  const Graph g = loadSaved(s.graph);
  const ParamSpec* path = g.find("ball")->param("path");
  ASSERT_NE(path, nullptr) << read(s.graph);
  EXPECT_EQ(std::filesystem::path(std::get<std::string>(path->value)),
            std::filesystem::absolute(s.dir.file("ct")));
}
