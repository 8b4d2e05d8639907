// Loading graph files: every error names file, line, column, node and what would be valid.
#include <gtest/gtest.h>

#include "graph/graph_yaml.h"
#include "nodes.h"

using namespace strata;

namespace {

std::string errorsOf(const std::string& yaml) {
  Diagnostics d;
  parseGraph(yaml, "g.yaml", builtinRegistry(), d);
  return d.str();
}

const char* kHeader = "strata: 1\nname: t\nnodes:\n";

}  // namespace

TEST(GraphLoad, ReadsNodesInFileOrderWithLocations) {
  Diagnostics d;
  Graph g = parseGraph(std::string(kHeader) +
                           "  cam: {type: Camera, width: 64}\n"
                           "  surf: {type: Surfaces, iso: [0.5]}\n",
                       "g.yaml", builtinRegistry(), d);
  ASSERT_TRUE(d.ok()) << d.str();
  ASSERT_EQ(g.nodes.size(), 2u);
  EXPECT_EQ(g.nodes[0].id, "cam");
  EXPECT_EQ(g.nodes[1].id, "surf");
  EXPECT_EQ(g.nodes[0].loc.line, 4);
  EXPECT_EQ(std::get<int64_t>(g.nodes[0].param("width")->value), 64);
  EXPECT_EQ(g.name, "t");
}

TEST(GraphLoad, UnknownNodeTypeSuggestsTheClosest) {
  EXPECT_EQ(errorsOf(std::string(kHeader) + "  beauty: {type: IsoBeuty}\n"),
            "g.yaml:4:18: node 'beauty': unknown node type 'IsoBeuty' \xE2\x80\x94 did you mean "
            "'IsoBeauty'?\n");
}

TEST(GraphLoad, UnknownParameterSuggestsTheClosest) {
  EXPECT_EQ(errorsOf(std::string(kHeader) + "  cam: {type: Camera, widht: 64}\n"),
            "g.yaml:4:23: node 'cam': Camera has no parameter or input 'widht' \xE2\x80\x94 did "
            "you mean 'width'?\n");
}

TEST(GraphLoad, ValueOutOfRangeNamesTheRange) {
  EXPECT_EQ(errorsOf(std::string(kHeader) + "  cam: {type: Camera, fov: 200}\n"),
            "g.yaml:4:28: node 'cam': parameter 'fov' = 200 is out of range [0.01, 179]\n");
}

TEST(GraphLoad, WrongValueTypeSaysWhatIsExpected) {
  EXPECT_EQ(errorsOf(std::string(kHeader) + "  cam: {type: Camera, width: wide}\n"),
            "g.yaml:4:30: node 'cam': parameter 'width' expects an integer, got 'wide'\n");
  EXPECT_NE(errorsOf(std::string(kHeader) + "  cam: {type: Camera, width: 1.5}\n")
                .find("expects an integer"),
            std::string::npos);
}

TEST(GraphLoad, EnumListsItsChoices) {
  EXPECT_NE(errorsOf(std::string(kHeader) + "  e: {type: Environment, kind: unifrom}\n")
                .find("has no choice 'unifrom' \xE2\x80\x94 did you mean 'uniform'?"),
            std::string::npos);
}

TEST(GraphLoad, MalformedYamlGivesLineAndColumn) {
  const std::string e = errorsOf(std::string(kHeader) + "  cam: {type: Camera, width: [64\n");
  EXPECT_EQ(e.rfind("g.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
}

TEST(GraphLoad, MissingOrWrongVersionIsAnError) {
  Diagnostics d;
  parseGraph("name: t\nnodes: {}\n", "g.yaml", builtinRegistry(), d);
  EXPECT_NE(d.str().find("missing format version"), std::string::npos);
  EXPECT_NE(errorsOf("strata: 9\nnodes: {}\n").find("graph format version 9 is not supported"),
            std::string::npos);
}

TEST(GraphLoad, DuplicateIdsAndBadLinksAreReported) {
  EXPECT_NE(errorsOf(std::string(kHeader) + "  a: {type: Camera}\n  a: {type: Camera}\n")
                .find("used twice"),
            std::string::npos);
  EXPECT_NE(errorsOf(std::string(kHeader) + "  h: {type: FirstHit, volume: 'v..x'}\n")
                .find("is not a link"),
            std::string::npos);
  EXPECT_NE(errorsOf(std::string(kHeader) + "  v: {type: Volume, path: a.raw, path: b.raw}\n")
                .find("key 'path' is given twice"),
            std::string::npos);
}

TEST(GraphLoad, MultiInputEntriesCarryTheirAttributes) {
  Diagnostics d;
  Graph g = parseGraph(std::string(kHeader) +
                           "  c:\n    type: Composite\n    layers:\n"
                           "      - {input: b.diffuse, gain: [1, 0.5, 0.25], mode: multiply}\n"
                           "      - b.specular\n",
                       "g.yaml", builtinRegistry(), d);
  ASSERT_TRUE(d.ok()) << d.str();
  const InputSpec* in = g.nodes[0].input("layers");
  ASSERT_NE(in, nullptr);
  ASSERT_EQ(in->links.size(), 2u);
  EXPECT_EQ(in->links[0].from.text(), "b.diffuse");
  EXPECT_EQ(in->links[1].from.text(), "b.specular");
  EXPECT_EQ(in->links[0].attrs.size(), 2u);
  EXPECT_NE(
      errorsOf(std::string(kHeader) + "  c: {type: Composite, layers: [{input: b, gian: 2}]}\n")
          .find("has no attribute 'gian' \xE2\x80\x94 did you mean 'gain'?"),
      std::string::npos);
}

TEST(GraphLoad, OverridesUseTheSameChecks) {
  Diagnostics d;
  Graph g =
      parseGraph(std::string(kHeader) + "  cam: {type: Camera}\n", "g.yaml", builtinRegistry(), d);
  EXPECT_EQ(applyOverride(g, builtinRegistry(), "cam.width=128"), "");
  EXPECT_EQ(std::get<int64_t>(g.nodes[0].param("width")->value), 128);
  EXPECT_NE(applyOverride(g, builtinRegistry(), "cam.fov=0").find("out of range"),
            std::string::npos);
  EXPECT_NE(applyOverride(g, builtinRegistry(), "cma.fov=10").find("did you mean 'cam'"),
            std::string::npos);
  EXPECT_NE(applyOverride(g, builtinRegistry(), "cam.fvo=10").find("did you mean 'fov'"),
            std::string::npos);
  EXPECT_NE(applyOverride(g, builtinRegistry(), "camfov").find("node.param=value"),
            std::string::npos);
}
