// The command layer: every edit checked, all-or-nothing, undoable; slider drags merge.
#include <gtest/gtest.h>

#include "graph/compiler.h"
#include "graph/graph_editor.h"
#include "graph/graph_yaml.h"
#include "nodes.h"

using namespace strata;

namespace {

Graph start() {
  Diagnostics d;
  Graph g = parseGraph(
      "strata: 1\nname: e\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere}\n"
      "  cam: {type: Camera}\n"
      "  sky: {type: Environment, kind: uniform}\n"
      "  surf: {type: Surfaces, iso: [0.5]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
      "  comp: {type: Composite, layers: [beauty.diffuse, {input: beauty.specular, gain: 0.5}]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n",
      "e.yaml", builtinRegistry(), d);
  EXPECT_TRUE(d.ok()) << d.str();
  return g;
}

std::string text(const GraphEditor& e) {
  return saveGraph(e.graph(), builtinRegistry());
}

bool compiles(const Graph& g) {
  Diagnostics d;
  return compileGraph(g, builtinRegistry(), d).ok;
}

}  // namespace

TEST(GraphEditor, AddConnectAndUndoEverything) {
  GraphEditor e(start(), builtinRegistry());
  const std::string original = text(e);
  EXPECT_EQ(e.addNode("AmbientOcclusion", "ao", {120, 40}), "");
  EXPECT_EQ(e.connect("ao", "hit", "hit"), "");
  EXPECT_EQ(e.connect("comp", "layers", "ao"), "");
  EXPECT_EQ(e.setLinkAttr("comp", "layers", 2, "mode", "multiply"), "");
  EXPECT_TRUE(compiles(e.graph()));
  EXPECT_NE(text(e).find("{input: ao, mode: multiply}"), std::string::npos) << text(e);
  EXPECT_NE(text(e).find("ao: [120, 40]"), std::string::npos) << text(e);
  EXPECT_TRUE(e.dirty());
  while (e.undo()) {
  }
  EXPECT_EQ(text(e), original);
  EXPECT_FALSE(e.dirty());
  while (e.redo()) {
  }
  EXPECT_NE(text(e).find("{input: ao, mode: multiply}"), std::string::npos);
}

TEST(GraphEditor, RefusedEditsSayWhyAndChangeNothing) {
  GraphEditor e(start(), builtinRegistry());
  const std::string before = text(e);
  EXPECT_NE(e.addNode("IsoBeuty", "x").find("did you mean 'IsoBeauty'"), std::string::npos);
  EXPECT_NE(e.addNode("Camera", "cam").find("exists already"), std::string::npos);
  EXPECT_NE(e.connect("hit", "volume", "cam").find("takes Volume, not Camera"), std::string::npos);
  EXPECT_NE(e.connect("surf", "volume", "hit").find("no input"), std::string::npos);
  EXPECT_NE(e.canConnect("comp", "layers", "comp").find("cannot feed itself"), std::string::npos);
  EXPECT_NE(e.connect("comp", "layers", "beauty.difuse").find("did you mean 'diffuse'"),
            std::string::npos);
  EXPECT_NE(e.setParam("cam", "fov", "500").find("out of range"), std::string::npos);
  EXPECT_NE(e.setParam("cam", "fvo", "5").find("did you mean 'fov'"), std::string::npos);
  EXPECT_NE(e.setLinkAttr("comp", "layers", 1, "gian", "2").find("did you mean 'gain'"),
            std::string::npos);
  EXPECT_NE(e.disconnect("comp", "layers", 7).find("no link 7"), std::string::npos);
  EXPECT_EQ(text(e), before);
  EXPECT_FALSE(e.canUndo());
}

TEST(GraphEditor, SliderDragsMergeIntoOneUndoStep) {
  GraphEditor e(start(), builtinRegistry());
  for (double g : {0.6, 0.7, 0.8, 0.9})
    EXPECT_EQ(e.setLinkAttr("comp", "layers", 1, "gain", std::to_string(g)), "");
  EXPECT_EQ(e.setParam("cam", "azimuth", "10"), "");
  EXPECT_EQ(e.setParam("cam", "azimuth", "20"), "");
  EXPECT_TRUE(e.undo());  // azimuth back to the default
  EXPECT_EQ(e.graph().find("cam")->param("azimuth"), nullptr);
  EXPECT_TRUE(e.undo());  // the whole drag
  EXPECT_EQ(std::get<double>(e.graph().find("comp")->input("layers")->links[1].attrs[0].value),
            0.5);
  EXPECT_FALSE(e.canUndo());
}

TEST(GraphEditor, RemovingANodeRemovesItsLinks) {
  GraphEditor e(start(), builtinRegistry());
  EXPECT_EQ(e.removeNode("beauty"), "");
  EXPECT_EQ(e.graph().find("comp")->input("layers"), nullptr);
  EXPECT_EQ(e.graph().find("beauty"), nullptr);
  EXPECT_TRUE(e.undo());
  EXPECT_EQ(e.graph().find("comp")->input("layers")->links.size(), 2u);
}

TEST(GraphEditor, ReorderRenameAndMove) {
  GraphEditor e(start(), builtinRegistry());
  EXPECT_EQ(e.moveLink("comp", "layers", 1, 0), "");
  EXPECT_EQ(e.graph().find("comp")->input("layers")->links[0].from.text(), "beauty.specular");
  EXPECT_EQ(e.renameNode("beauty", "lit"), "");
  EXPECT_EQ(e.graph().find("comp")->input("layers")->links[0].from.text(), "lit.specular");
  EXPECT_TRUE(compiles(e.graph()));
  EXPECT_EQ(e.moveNode("lit", {5, 6}), "");
  EXPECT_EQ(e.moveNode("lit", {7, 8}), "");
  EXPECT_EQ(e.graph().editor.back().xy, (std::array<double, 2>{7, 8}));
  e.undo();  // both moves are one step
  EXPECT_TRUE(e.graph().editor.empty());
  EXPECT_EQ(e.resetParam("comp", "background"), "");  // already the default: no step
  e.markSaved();
  EXPECT_FALSE(e.dirty());
}

TEST(GraphEditor, RefusesLinksThatCloseACycle) {
  GraphEditor e(start(), builtinRegistry());
  EXPECT_EQ(e.addNode("AmbientOcclusion", "ao"), "");
  EXPECT_EQ(e.canConnect("ao", "hit", "hit"), "");
  EXPECT_EQ(e.connect("ao", "hit", "hit"), "");
  // FirstHit takes no image, so build the cycle through Composite: comp → comp2 → comp.
  EXPECT_EQ(e.addNode("Composite", "comp2"), "");
  EXPECT_EQ(e.connect("comp2", "layers", "comp"), "");
  const std::string why = e.canConnect("comp", "layers", "comp2");
  EXPECT_NE(why.find("cycle"), std::string::npos) << why;
  EXPECT_EQ(e.connect("comp", "layers", "comp2"), why);
  EXPECT_TRUE(compiles(e.graph()));
}

TEST(GraphEditor, GroupsAreOneUndoStepAndFreshIdsAreFree) {
  GraphEditor e(start(), builtinRegistry());
  const std::string before = text(e);
  e.beginGroup();
  EXPECT_EQ(e.moveNode("cam", {10, 10}), "");
  EXPECT_EQ(e.moveNode("vol", {10, 90}), "");
  EXPECT_EQ(e.setParam("cam", "azimuth", "40"), "");
  e.endGroup();
  EXPECT_EQ(e.setParam("cam", "azimuth", "50"), "");
  EXPECT_TRUE(e.undo());  // the azimuth after the group
  EXPECT_NE(text(e).find("azimuth: 40"), std::string::npos);
  EXPECT_TRUE(e.undo());  // the whole group
  EXPECT_EQ(text(e), before);
  EXPECT_FALSE(e.canUndo());
  EXPECT_EQ(e.freshId("Camera"), "camera");
  EXPECT_EQ(e.addNode("Camera", "camera"), "");
  EXPECT_EQ(e.freshId("Camera"), "camera2");
}

namespace {

// A stack where one node (sss) feeds two layers, and beauty.specular one.
Graph layered() {
  Diagnostics d;
  Graph g = parseGraph(
      "strata: 1\nname: l\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere}\n"
      "  cam: {type: Camera}\n"
      "  sky: {type: Environment, kind: uniform}\n"
      "  tf: {type: TransferFunction}\n"
      "  surf: {type: Surfaces, iso: [0.3, 0.6]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
      "  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf}\n"
      "  comp: {type: Composite, layers: [beauty.diffuse, {input: beauty.specular, gain: 0.5}, "
      "sss, {input: sss.attenuation, mode: multiply}]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n",
      "l.yaml", builtinRegistry(), d);
  EXPECT_TRUE(d.ok()) << d.str();
  return g;
}

const Value* attr(const Graph& g, int layer, const std::string& name) {
  for (const auto& a : g.find("comp")->input("layers")->links[layer].attrs)
    if (a.name == name) return &a.value;
  return nullptr;
}

}  // namespace

TEST(GraphEditor, SetByNameReachesLinkAttributesEveryWay) {
  GraphEditor e(layered(), builtinRegistry());
  EXPECT_EQ(e.setByName("comp.layers.1.gain", "0"), "");  // the editor's script naming
  EXPECT_EQ(*attr(e.graph(), 1, "gain"), Value(0.0));
  EXPECT_EQ(e.setByName("comp.layers[0].gain", "2"), "");
  EXPECT_EQ(*attr(e.graph(), 0, "gain"), Value(2.0));
  EXPECT_EQ(e.setByName("comp.layers[beauty.specular].gain", "[1, 0.5, 0.5]"), "");
  EXPECT_EQ(*attr(e.graph(), 1, "gain"), Value(std::vector<double>{1, 0.5, 0.5}));
  // `sss` written bare is sss.scatter, its first output: both spellings find layer 2.
  EXPECT_EQ(e.setByName("comp.layers[sss.scatter].enabled", "false"), "");
  EXPECT_EQ(*attr(e.graph(), 2, "enabled"), Value(false));
  EXPECT_EQ(e.setByName("comp.layers[sss.attenuation].mode", "add"), "");
  EXPECT_EQ(*attr(e.graph(), 3, "mode"), Value(std::string("add")));
  EXPECT_EQ(e.setByName("comp.layers[beauty.diffuse].color", "[1, 0.9, 0.8]"), "");
  EXPECT_EQ(*attr(e.graph(), 0, "color"), Value(std::vector<double>{1, 0.9, 0.8}));
  EXPECT_EQ(e.setByName("cam.azimuth", "30"), "");  // plain parameters still work
  EXPECT_EQ(e.graph().find("cam")->param("azimuth")->value, Value(30.0));
  // Each is one undoable command.
  for (int i = 0; i < 7; ++i) EXPECT_TRUE(e.undo());
  EXPECT_EQ(saveGraph(e.graph(), builtinRegistry()), saveGraph(layered(), builtinRegistry()));
}

TEST(GraphEditor, SetByNameSaysWhichLinkWhenItIsNotOne) {
  GraphEditor e(layered(), builtinRegistry());
  const std::string before = saveGraph(e.graph(), builtinRegistry());
  // sss feeds two layers: the error lists both, with the names that pick each.
  const std::string twice = e.setByName("comp.layers[sss].gain", "2");
  EXPECT_NE(twice.find("'sss' feeds 2 links of comp.layers: 2 (sss.scatter), 3 (sss.attenuation)"),
            std::string::npos)
      << twice;
  EXPECT_NE(twice.find("comp.layers[sss.scatter]"), std::string::npos) << twice;
  const std::string nowhere = e.setByName("comp.layers[ao].gain", "2");
  EXPECT_NE(nowhere.find("no link of comp.layers comes from 'ao'"), std::string::npos) << nowhere;
  EXPECT_NE(nowhere.find("0 (beauty.diffuse), 1 (beauty.specular)"), std::string::npos) << nowhere;
  EXPECT_NE(e.setByName("comp.layers.4.gain", "1").find("has no link 4"), std::string::npos);
  EXPECT_NE(e.setByName("comp.layers.1.gian", "1").find("did you mean 'gain'"), std::string::npos);
  EXPECT_NE(e.setByName("comp.layers.1.gain", "-1").find("out of range"), std::string::npos);
  EXPECT_NE(e.setByName("comp.layers.1.mode", "screen").find("no choice 'screen'"),
            std::string::npos);
  EXPECT_NE(e.setByName("comp.layers=1", "1").find("no parameter"), std::string::npos);
  EXPECT_NE(e.setByName("comp.layers", "1").find("is a list of links, not a parameter"),
            std::string::npos);
  EXPECT_NE(e.setByName("comp.layrs.1.gain", "1").find("did you mean 'layers'"), std::string::npos);
  EXPECT_NE(e.setByName("hit.volume.0.gain", "1").find("single input"), std::string::npos);
  EXPECT_NE(e.setByName("comp.layers.beauty.gain", "1").find("comp.layers[beauty"),
            std::string::npos);
  EXPECT_NE(e.setByName("comp.layers[1.gain", "1").find("missing ']'"), std::string::npos);
  EXPECT_NE(e.setByName("cmp.layers.1.gain", "1").find("did you mean 'comp'"), std::string::npos);
  EXPECT_EQ(saveGraph(e.graph(), builtinRegistry()), before);
  EXPECT_FALSE(e.canUndo());
}

TEST(GraphEditor, SetOverridesReachLayersThroughTheCommandLineParser) {
  Graph g = layered();
  EXPECT_EQ(applyOverride(g, builtinRegistry(), "comp.layers.1.gain=0"), "");
  EXPECT_EQ(*attr(g, 1, "gain"), Value(0.0));
  EXPECT_EQ(applyOverride(g, builtinRegistry(), "comp.layers[beauty.specular].gain=[1,0.5,0.5]"),
            "");
  EXPECT_EQ(*attr(g, 1, "gain"), Value(std::vector<double>{1, 0.5, 0.5}));
  const std::string e = applyOverride(g, builtinRegistry(), "comp.layers[sss].gain=2");
  EXPECT_EQ(e.rfind("--set comp.layers[sss].gain: 'sss' feeds 2 links", 0), 0u) << e;
}

TEST(GraphEditor, OneElementOfAPerSurfaceListHasAName) {
  Graph g = layered();  // surf: two isovalues, kd and color left at their one-value defaults
  GraphEditor e(g, builtinRegistry());
  // The second surface's kd: the one value for both (0.8) is spread, then the element set.
  EXPECT_EQ(e.setByName("surf.kd[1]", "0.7"), "");
  EXPECT_EQ(e.graph().find("surf")->param("kd")->value, Value(std::vector<double>{0.8, 0.7}));
  EXPECT_EQ(e.setByName("surf.kd[0]", "0.5"), "");
  EXPECT_EQ(e.graph().find("surf")->param("kd")->value, Value(std::vector<double>{0.5, 0.7}));
  // The parameter's own range still holds for the element.
  EXPECT_EQ(e.setByName("surf.iso[1]", "0.65"), "");
  EXPECT_EQ(e.graph().find("surf")->param("iso")->value, Value(std::vector<double>{0.3, 0.65}));
  EXPECT_NE(e.setByName("surf.kd[1]", "1.5").find("1.5"), std::string::npos);
  // Out of range, with what is valid; a list with no values; a parameter that is no list.
  EXPECT_NE(e.setByName("surf.kd[2]", "0.5").find("no element 2 (valid: 0 to 1)"),
            std::string::npos);
  EXPECT_NE(e.setByName("surf.color[0]", "[1, 0, 0]").find("give the whole list"),
            std::string::npos);
  EXPECT_NE(e.setByName("cam.azimuth[0]", "3").find("not a list"), std::string::npos);
  EXPECT_NE(e.setByName("surf.kd[x]", "3").find("by its index"), std::string::npos);
  // A tuple list's element is a tuple: one colour for both surfaces, then the second's own.
  EXPECT_EQ(e.setByName("surf.color", "[[0.9, 0.9, 0.9]]"), "");
  EXPECT_EQ(e.setByName("surf.color[1]", "[1, 0, 0]"), "");
  EXPECT_EQ(e.graph().find("surf")->param("color")->value,
            Value(std::vector<Tuple>{{0.9, 0.9, 0.9}, {1, 0, 0}}));
  // Through --set as a user writes it; and every change undoes (edits of one value in a row
  // merge into one step, as a slider's do).
  EXPECT_EQ(applyOverride(g, builtinRegistry(), "surf.shininess[1]=40"), "");
  EXPECT_EQ(g.find("surf")->param("shininess")->value, Value(std::vector<double>{20, 40}));
  EXPECT_TRUE(e.undo());
  while (e.undo()) {
  }
  EXPECT_EQ(saveGraph(e.graph(), builtinRegistry()), saveGraph(layered(), builtinRegistry()));
}
