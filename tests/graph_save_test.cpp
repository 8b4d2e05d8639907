// Saving: load → save → load is the same graph; defaults and order as the user left them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "graph/graph_yaml.h"
#include "graph/param_view.h"
#include "nodes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

const char* kGraph =
    "strata: 1\n"
    "name: roundtrip\n"
    "nodes:\n"
    "  vol: {type: Volume, path: data/head.nii.gz, window: [0, 200]}\n"
    "  cam: {type: Camera, width: 320, height: 200, azimuth: 30.5, fov: 30}\n"
    "  surf: {type: Surfaces, iso: [40, 90.25], kd: [0.8, 0.6], color: [[1, 0.5, 0.25], [1, 1, "
    "1]]}\n"
    "  sky: {type: Environment, kind: uniform, color: [1, 0.9, 0.8]}\n"
    "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
    "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 3}\n"
    "  comp:\n"
    "    type: Composite\n"
    "    layers:\n"
    "      - {input: beauty.diffuse, gain: 0.1}\n"
    "      - {input: beauty.specular, gain: [1, 0.5, 2], mode: multiply, enabled: false}\n"
    "  out: {type: Output, image: comp, path: o.exr, layers: [hit.depth, {input: hit.normal, name: "
    "nrm}]}\n"
    "editor:\n"
    "  positions: {vol: [10, 20.5], cam: [-3, 4]}\n";

Graph load(const std::string& text) {
  Diagnostics d;
  Graph g = parseGraph(text, "g.yaml", builtinRegistry(), d);
  EXPECT_TRUE(d.ok()) << d.str();
  return g;
}

void expectSameGraph(const Graph& a, const Graph& b) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_EQ(a.name, b.name);
  for (size_t i = 0; i < a.nodes.size(); ++i) {
    const NodeSpec &x = a.nodes[i], &y = b.nodes[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.type, y.type);
    // Same effective values (a value equal to its default may be left out when saved).
    const NodeDecl* decl = builtinRegistry().find(x.type);
    const ParamView px(decl->params, x.params), py(decl->params, y.params);
    for (const auto& d : decl->params)
      EXPECT_EQ(px.get(d.name), py.get(d.name)) << x.id << "." << d.name;
    ASSERT_EQ(x.inputs.size(), y.inputs.size()) << x.id;
    for (size_t k = 0; k < x.inputs.size(); ++k) {
      ASSERT_EQ(x.inputs[k].links.size(), y.inputs[k].links.size());
      for (size_t l = 0; l < x.inputs[k].links.size(); ++l) {
        EXPECT_EQ(x.inputs[k].links[l].from.text(), y.inputs[k].links[l].from.text());
        const auto& ld = decl->input(x.inputs[k].name)->linkParams;
        const ParamView ax(ld, x.inputs[k].links[l].attrs), ay(ld, y.inputs[k].links[l].attrs);
        for (const auto& d : ld) EXPECT_EQ(ax.get(d.name), ay.get(d.name)) << x.id << "." << d.name;
      }
    }
  }
  ASSERT_EQ(a.editor.size(), b.editor.size());
  for (size_t i = 0; i < a.editor.size(); ++i) {
    EXPECT_EQ(a.editor[i].node, b.editor[i].node);
    EXPECT_EQ(a.editor[i].xy, b.editor[i].xy);
  }
}

}  // namespace

TEST(GraphSave, RoundTripKeepsEverything) {
  const Graph a = load(kGraph);
  const std::string saved = saveGraph(a, builtinRegistry());
  const Graph b = load(saved);
  expectSameGraph(a, b);
  EXPECT_EQ(saveGraph(b, builtinRegistry()), saved) << "saving is not stable";
}

TEST(GraphSave, WritesWhatTheUserWroteAndNothingElse) {
  const std::string saved = saveGraph(load(kGraph), builtinRegistry());
  // fov: 30 equals the default but was written, so it stays: its meaning must not depend on a
  // later version's default. Unwritten parameters (FirstHit's step) stay unwritten.
  EXPECT_NE(saved.find("fov: 30"), std::string::npos) << saved;
  EXPECT_NE(saved.find("azimuth: 30.5"), std::string::npos) << saved;
  EXPECT_EQ(saved.find("step"), std::string::npos) << saved;
  // Links without attributes stay bare names.
  EXPECT_NE(saved.find("{input: hit.normal, name: nrm}"), std::string::npos) << saved;
  EXPECT_NE(saved.find("- hit.depth"), std::string::npos) << saved;
}

TEST(GraphSave, AtomicSaveLeavesNoTemporaryFiles) {
  test::TempDir dir;
  const Graph a = load(kGraph);
  saveGraphFile(a, builtinRegistry(), dir.file("g.yaml"));
  EXPECT_EQ(dir.listing(), (std::vector<std::string>{"g.yaml"}));
  Diagnostics d;
  const Graph b = loadGraphFile(dir.file("g.yaml"), builtinRegistry(), d);
  ASSERT_TRUE(d.ok()) << d.str();
  expectSameGraph(a, b);
  // A folder that does not exist: an error, and nothing is created.
  EXPECT_THROW(saveGraphFile(a, builtinRegistry(), dir.file("missing/g.yaml")), Error);
}

TEST(GraphSave, EveryShippedGraphRoundTrips) {
  for (const auto& e : std::filesystem::directory_iterator(STRATA_SOURCE_DIR "/graphs")) {
    Diagnostics d;
    const Graph a = loadGraphFile(e.path().string(), builtinRegistry(), d);
    ASSERT_TRUE(d.ok()) << d.str();
    expectSameGraph(a, load(saveGraph(a, builtinRegistry())));
  }
}
