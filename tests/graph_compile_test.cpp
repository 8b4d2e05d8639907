// The compiler without GL: order, pruning, links, types, required inputs, cycles.
#include <gtest/gtest.h>

#include "graph/compiler.h"
#include "graph/graph_yaml.h"
#include "nodes.h"

using namespace strata;

namespace {

struct Compiled {
  Graph graph;
  CompiledGraph compiled;
  std::string errors;
  std::vector<std::string> order() const {
    std::vector<std::string> ids;
    for (const auto& n : compiled.order) ids.push_back(graph.nodes[n.node].id);
    return ids;
  }
};

Compiled compile(const std::string& nodes) {
  Compiled c;
  Diagnostics d;
  c.graph = parseGraph("strata: 1\nname: t\nnodes:\n" + nodes, "g.yaml", builtinRegistry(), d);
  if (d.ok()) c.compiled = compileGraph(c.graph, builtinRegistry(), d);
  c.errors = d.str();
  return c;
}

// Deliberately listed out of dependency order, with an unused AO-style branch.
const char* kStack =
    "  out: {type: Output, image: comp, path: o.exr}\n"
    "  comp: {type: Composite, layers: [beauty.diffuse]}\n"
    "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
    "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
    "  unused: {type: IsoBeauty, hit: hit, environment: sky}\n"
    "  vol: {type: Volume, procedural: sphere}\n"
    "  sky: {type: Environment, kind: uniform}\n"
    "  cam: {type: Camera}\n"
    "  surf: {type: Surfaces, iso: [0.5]}\n"
    "  lonely: {type: TransferFunction}\n";

}  // namespace

TEST(Compile, OrdersDependenciesFirstAndPrunesWhatNoOutputReaches) {
  const Compiled c = compile(kStack);
  ASSERT_TRUE(c.compiled.ok) << c.errors;
  const auto order = c.order();
  auto pos = [&](const std::string& id) {
    return std::find(order.begin(), order.end(), id) - order.begin();
  };
  EXPECT_EQ(order.size(), 8u);
  EXPECT_LT(pos("vol"), pos("hit"));
  EXPECT_LT(pos("cam"), pos("hit"));
  EXPECT_LT(pos("hit"), pos("beauty"));
  EXPECT_LT(pos("beauty"), pos("comp"));
  EXPECT_EQ(order.back(), "out");
  EXPECT_EQ(c.compiled.pruned, (std::vector<std::string>{"unused", "lonely"}));
}

TEST(Compile, LinkToTheWrongPortTypeNamesBothTypes) {
  const Compiled c = compile(
      "  cam: {type: Camera}\n"
      "  hit: {type: FirstHit, volume: cam, camera: cam, surfaces: cam}\n"
      "  out: {type: Output, image: hit.depth, png: o.png}\n");
  EXPECT_NE(
      c.errors.find("g.yaml:5:33: node 'hit': input 'volume' expects Volume, but 'cam' is Camera"),
      std::string::npos)
      << c.errors;
  EXPECT_NE(c.errors.find("node 'out': input 'image' expects Color, but 'hit.depth' is Depth"),
            std::string::npos)
      << c.errors;
}

TEST(Compile, UnknownPortAndNodeSuggestTheClosest) {
  const Compiled c = compile(
      "  cam: {type: Camera}\n"
      "  comp: {type: Composite, layers: [beauty.difuse, bauty]}\n"
      "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
      "  out: {type: Output, image: comp, png: o.png}\n");
  EXPECT_NE(c.errors.find(
                "IsoBeauty 'beauty' has no output 'difuse' \xE2\x80\x94 did you mean 'diffuse'?"),
            std::string::npos)
      << c.errors;
  EXPECT_NE(c.errors.find("links to unknown node 'bauty' \xE2\x80\x94 did you mean 'beauty'?"),
            std::string::npos)
      << c.errors;
}

TEST(Compile, MissingRequiredInputSaysWhatItExpects) {
  const Compiled c = compile(
      "  hit: {type: FirstHit}\n"
      "  out: {type: Output, image: hit.mask, png: o.png}\n");
  EXPECT_NE(
      c.errors.find("g.yaml:4:8: node 'hit': missing required input 'volume' (expects Volume)"),
      std::string::npos)
      << c.errors;
}

TEST(Compile, CycleNamesItsNodes) {
  const Compiled c = compile(
      "  a: {type: Composite, layers: [b]}\n"
      "  b: {type: Composite, layers: [c]}\n"
      "  c: {type: Composite, layers: [a]}\n"
      "  out: {type: Output, image: a, png: o.png}\n");
  EXPECT_NE(c.errors.find("cycle: a -> b -> c -> a"), std::string::npos) << c.errors;
  EXPECT_FALSE(c.compiled.ok);
}

TEST(Compile, GraphWithoutOutputIsAnError) {
  EXPECT_NE(compile("  cam: {type: Camera}\n").errors.find("no Output node"), std::string::npos);
}

TEST(Compile, NodeChecksRunOnTheDeclaration) {
  EXPECT_NE(compile("  s: {type: Surfaces, iso: [0.2, 0.5], kd: [1, 1, 1]}\n"
                    "  out: {type: Output, image: s, png: o.png}\n")
                .errors.find("'kd' has 3 values for 2 surfaces"),
            std::string::npos);
  EXPECT_NE(compile("  o: {type: Output, image: c}\n  c: {type: Composite}\n")
                .errors.find("needs 'path'"),
            std::string::npos);
}

TEST(Compile, LayerStackInputsAreValidated) {
  const std::string base =
      "  vol: {type: Volume, procedural: sphere}\n"
      "  cam: {type: Camera}\n"
      "  sky: {type: Environment, kind: uniform}\n"
      "  tf: {type: TransferFunction}\n"
      "  surf: {type: Surfaces, iso: [0.5]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  out: {type: Output, image: comp, png: o.png}\n"
      "  comp: {type: Composite, layers: [sc]}\n";
  EXPECT_NE(compile(base + "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf}\n")
                .errors.find("node 'sc': needs 2 surfaces (from: 0, to: 1), but 'surf' has 1"),
            std::string::npos);
  EXPECT_NE(
      compile(base + "  sc: {type: FastScatter, hit: hit, environment: sky, transfer: tf, to: 0}\n")
          .errors.find("'to' must name another surface"),
      std::string::npos);
  EXPECT_NE(compile(base +
                    "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 0}\n")
                .errors.find("'primary' = 0 is out of range"),
            std::string::npos);
  EXPECT_NE(compile(base + "  sc: {type: AmbientOcclusion, hit: hit, steps: -1}\n")
                .errors.find("'steps' = -1 is out of range"),
            std::string::npos);
  EXPECT_NE(compile(base + "  sc: {type: AmbientOcclusion, hit: hit, step_length: 0}\n")
                .errors.find("'step_length' = 0 is out of range"),
            std::string::npos);
  std::string ior = base + "  sc: {type: Transmission, hit: hit, environment: sky, transfer: tf}\n";
  ior.replace(ior.find("iso: [0.5]"), 10, "iso: [0.5], ior: 0");
  EXPECT_NE(compile(ior).errors.find("'ior' = 0 is out of range"), std::string::npos);
  EXPECT_TRUE(
      compile(base + "  sc: {type: Transmission, hit: hit, environment: sky, transfer: tf}\n")
          .compiled.ok);
}
