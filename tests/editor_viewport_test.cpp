// The editor's viewport: it shows what a batch render of the graph writes, a cut's handle drags
// with undo while a plain drag still orbits, the denoised toggle smooths it without touching the
// graph, and a pass whose frame is long renders in chunks between UI frames.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>

#include "graph/graph_yaml.h"
#include "io/image_io.h"
#include "nodes.h"
#include "support/editor_session.h"
#include "support/test_support.h"

using namespace strata;

namespace {

const char* kGraph = test::kSphereGraph;
std::string read(const std::string& path) {
  return test::readFile(path);
}
Graph loadSaved(const std::string& path) {
  return test::loadSavedGraph(path);
}
struct Session : test::EditorSession {
  Session(const char* text = kGraph) : EditorSession(text) {}
};
// Opens the layer's gain widget in the inspector: select the composite first.
const char* kSelectComp = "settle\nclick node:comp\nwait 3\n";

// The viewport crop against the batch render of the same graph (`strata render`, PNG): the
// editor must show what batch would write. The crop is the image scaled up; sample it at each
// batch pixel's centre. Both estimates are noisy (different frame counts), so compare means.
void expectViewportShowsTheRender(const std::string& crop, const std::string& graph,
                                  const test::TempDir& dir) {
  std::string out;
  ASSERT_EQ(test::runStrata(
                "render " + graph + " -o " + dir.file("batch") + " --set out.png=batch.png", &out),
            0)
      << out;
  const io::Image view = io::readImage(crop), ref = io::readImage(dir.file("batch/batch.png"));
  ASSERT_GT(view.width, ref.width);
  double diff = 0, spread = 0, mean = 0;
  const int n = ref.width * ref.height;
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const int vx = int((x + 0.5) * view.width / ref.width);
        const int vy = int((y + 0.5) * view.height / ref.height);
        const double v = view.at(vx, vy, c), r = ref.at(x, y, c);
        diff += std::abs(v - r);
        mean += r;
      }
  mean /= 3.0 * n;
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x) spread += std::abs(ref.at(x, y, 0) - mean);
  EXPECT_LT(diff / (3.0 * n), 0.04) << "the viewport differs from the batch render";
  // And the render is a picture (the sphere against the sky), not a flat fill.
  EXPECT_GT(spread / n, 0.03);
}

}  // namespace

TEST(Editor, ViewportShowsTheRenderedVolume) {
  Session s;
  const std::string shot = s.dir.file("view.png"), window = s.dir.file("window.png");
  std::string log;
  ASSERT_EQ(
      s.edit("settle\nwait 4\nscreenshot " + shot + " viewport.image\nscreenshot " + window + "\n",
             &log),
      0)
      << log;
  expectViewportShowsTheRender(shot, s.graph, s.dir);
  EXPECT_TRUE(std::filesystem::exists(window));
}

// The sphere opened by a plane through its centre (removing what lies above), caps on.
std::string cutGraph() {
  std::string g = kGraph;
  g.replace(g.find("hit: {type: FirstHit, volume: ball"), 34, "hit: {type: FirstHit, volume: cv");
  g.insert(g.find("  hit:"),
           "  lid: {type: CutPlane, space: world, point: [0, 0, 0], normal: [0, 0, 1]}\n"
           "  cv: {type: Cutaway, volume: ball, cuts: [{input: lid}]}\n");
  return g;
}

double number(const Graph& g, const std::string& node, const std::string& param) {
  const NodeSpec* n = g.find(node);
  const NodeDecl* d = n ? builtinRegistry().find(n->type) : nullptr;
  return d ? ParamView(d->params, n->params).number(param) : -1e9;
}

TEST(Editor, DraggingACutsHandleMovesItWithUndoAndAPlainDragStillOrbits) {
  const std::string g = cutGraph();
  Session s(g.c_str());
  // Up the screen is up the plane's normal (+z, the camera 20 degrees above the horizon).
  const std::string drag = "settle\ndrag cut:lid.offset cut:lid.offset+0,-40\nsettle\n";
  std::string log;
  ASSERT_EQ(s.edit(drag + "key ctrl+s\n", &log, "--max-passes 1"), 0) << log;
  Graph saved = loadSaved(s.graph);
  const double moved = number(saved, "lid", "offset");
  EXPECT_GT(moved, 0.02) << read(s.graph);
  EXPECT_EQ(number(saved, "cam", "azimuth"), 30.0) << "a drag on the handle must not orbit";
  EXPECT_EQ(number(saved, "cam", "elevation"), 20.0);
  // One drag, one undo step: undone, the file is what it was before.
  test::writeText(s.graph, g);
  ASSERT_EQ(s.edit(drag + "key ctrl+z\nsettle\nkey ctrl+s\n", &log, "--max-passes 1"), 0) << log;
  EXPECT_EQ(number(loadSaved(s.graph), "lid", "offset"), 0.0) << read(s.graph);
  // Beside the handle, the same drag orbits the camera and leaves the cut alone.
  test::writeText(s.graph, g);
  ASSERT_EQ(
      s.edit("settle\ndrag viewport.image@0.2,0.8 viewport.image@0.2,0.6\nsettle\nkey ctrl+s\n",
             &log, "--max-passes 1"),
      0)
      << log;
  saved = loadSaved(s.graph);
  EXPECT_EQ(number(saved, "lid", "offset"), 0.0);
  EXPECT_NE(number(saved, "cam", "elevation"), 20.0);
}

// Mean absolute difference between horizontally adjacent pixels over the image's middle
// third (the sphere): the grain a viewport shows.
double grain(const io::Image& img) {
  double d = 0;
  int n = 0;
  for (int y = img.height / 3; y < 2 * img.height / 3; ++y)
    for (int x = img.width / 3; x < 2 * img.width / 3; x += 2) {
      for (int c = 0; c < 3; ++c) d += std::abs(img.at(x + 2, y, c) - img.at(x, y, c));
      ++n;
    }
  return d / (3.0 * n);
}

TEST(Editor, DenoisedToggleSmoothsTheViewportAndSavesNothing) {
  // One frame (--max-passes 1) of 4 samples, viewed through the composite: the toggle puts a
  // Denoise behind each stochastic layer the stack reads — only those and the Composite run —
  // the grain falls, and the saved graph is the user's text, without any Denoise.
  Session s;
  std::string log;
  const std::string noisy = s.dir.file("noisy.png"), smooth = s.dir.file("smooth.png");
  ASSERT_EQ(s.edit(std::string(kSelectComp) + "settle\nscreenshot " + noisy +
                       " viewport.image\nclick viewport.denoised\nsettle\n"
                       "expect-ran __denoised_beauty_diffuse __denoised_beauty_specular comp\n"
                       "screenshot " +
                       smooth + " viewport.image\nkey ctrl+s\n",
                   &log, "--max-passes 1"),
            0)
      << log;
  const double before = grain(io::readImage(noisy)), after = grain(io::readImage(smooth));
  EXPECT_LT(after, 0.5 * before) << "grain " << before << " -> " << after;
  const Graph saved = loadSaved(s.graph);
  EXPECT_EQ(saved.nodes.size(), 8u) << read(s.graph);
  for (const auto& n : saved.nodes) EXPECT_NE(n.type, "Denoise") << read(s.graph);
  EXPECT_EQ(saved.find("comp")->input("layers")->links[0].from.node, "beauty");
}

// A pass that takes many UI frames (here 2^17 environment samples per pixel) renders in
// chunks between them: the UI keeps running (the script's clicks land while the pass is in
// progress), the node shows its progress, and Stop drops the pass part-way.
TEST(Editor, ALongPassRendersInChunksBetweenUiFramesAndStops) {
  std::string g = kGraph;
  const std::string counts = "diffuse_samples: 4, specular_samples: 4";
  g.replace(g.find(counts), counts.size(), "diffuse_samples: 65536, specular_samples: 65536");
  Session s(g.c_str());
  std::string log;
  ASSERT_EQ(s.edit("wait 6\nclick viewport.stop\nwait 2\n", &log), 0) << log;
  EXPECT_NE(log.find("beauty: a pass of it takes longer than a UI frame"), std::string::npos)
      << log;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("stopped: beauty at ([0-9]+)% of its pass")))
      << "Stop did not land while the frame was in progress:\n"
      << log;
  EXPECT_LT(std::stoi(m[1]), 100) << log;
}
