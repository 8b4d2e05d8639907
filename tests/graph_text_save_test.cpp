// Saving keeps the user's text: an unchanged graph saves byte for byte, an edit changes the
// lines it concerns and nothing else. Expected texts are written out here by hand.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "graph/graph_editor.h"
#include "graph/graph_text_save.h"
#include "graph/graph_yaml.h"
#include "nodes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

const Registry& reg() {
  return builtinRegistry();
}

Graph parse(const std::string& text) {
  Diagnostics d;
  Graph g = parseGraph(text, "g.yaml", reg(), d);
  EXPECT_TRUE(d.ok()) << d.str();
  return g;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Applies GraphEditor commands to the parsed text and saves in place.
TextSave edited(const std::string& text, const std::function<void(GraphEditor&)>& f) {
  GraphEditor e(parse(text), reg());
  f(e);
  return saveGraphText(e.graph(), reg(), text);
}

void ok(const std::string& e) {
  ASSERT_EQ(e, "");
}

// A graph as people write them: comments everywhere, flow and block nodes, aligned values,
// quoted strings, a block list, keys in their own order (inputs before parameters).
const char* kText =
    "# A hand-written graph.\n"
    "strata: 1\n"
    "name: hand   # the name\n"
    "\n"
    "nodes:\n"
    "  # resources\n"
    "  vol:  {type: Volume, procedural: sphere, dims: [16, 16, 16]}\n"
    "  sky:  {type: Environment, kind: uniform, color: [1, 1, 1]}   # a furnace\n"
    "  cam:  {type: Camera,   width: 32, height: 32}\n"
    "  surf:\n"
    "    type: Surfaces\n"
    "    iso:\n"
    "      - 0.5\n"
    "    kd: 0.8     # albedo\n"
    "  hit: {surfaces: surf, volume: vol, camera: cam, type: FirstHit}\n"
    "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 4}\n"
    "  comp:\n"
    "    type: Composite\n"
    "    layers:\n"
    "      - {input: beauty.diffuse, gain: 0.5}   # half\n"
    "      - beauty.specular\n"
    "  out: {type: Output, image: comp, path: \"o.exr\"}\n"
    "editor:\n"
    "  positions: {vol: [0, 0], cam: [0, 120]}\n";

// Lines of `b` that differ from `a`, after removing the common head and tail.
struct Diff {
  std::vector<std::string> removed, added;
};
Diff diff(const std::string& a, const std::string& b) {
  auto lines = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    std::string l;
    while (std::getline(ss, l)) v.push_back(l);
    return v;
  };
  const auto x = lines(a), y = lines(b);
  size_t head = 0;
  while (head < x.size() && head < y.size() && x[head] == y[head]) ++head;
  size_t tail = 0;
  while (tail < x.size() - head && tail < y.size() - head &&
         x[x.size() - 1 - tail] == y[y.size() - 1 - tail])
    ++tail;
  Diff d;
  d.removed.assign(x.begin() + head, x.end() - tail);
  d.added.assign(y.begin() + head, y.end() - tail);
  return d;
}

}  // namespace

TEST(TextSave, UnchangedGraphsSaveByteForByte) {
  for (const auto& e : std::filesystem::directory_iterator(STRATA_SOURCE_DIR "/graphs")) {
    const std::string text = readFile(e.path().string());
    const TextSave s = saveGraphText(parse(text), reg(), text);
    EXPECT_TRUE(s.preserved) << e.path() << ": " << s.why;
    EXPECT_EQ(s.text, text) << e.path();
  }
  const TextSave s = saveGraphText(parse(kText), reg(), kText);
  EXPECT_TRUE(s.preserved) << s.why;
  EXPECT_EQ(s.text, kText);
  // Windows line ends stay too.
  std::string crlf;
  for (char c : std::string(kText)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(saveGraphText(parse(crlf), reg(), crlf).text, crlf);
}

TEST(TextSave, AGainDragChangesOneLine) {
  const std::string text = readFile(STRATA_SOURCE_DIR "/graphs/preview.yaml");
  const TextSave s =
      edited(text, [](GraphEditor& e) { ok(e.setLinkAttr("comp", "layers", 2, "gain", "0.45")); });
  ASSERT_TRUE(s.preserved) << s.why;
  const Diff d = diff(text, s.text);
  ASSERT_EQ(d.removed, std::vector<std::string>{"      - {input: beauty.specular, gain: 0.6}"});
  ASSERT_EQ(d.added, std::vector<std::string>{"      - {input: beauty.specular, gain: 0.45}"});
}

TEST(TextSave, EditsKeepCommentsStyleAndOrder) {
  // A value in a flow node: its trailing comment and the odd spacing stay.
  TextSave s = edited(kText, [](GraphEditor& e) { ok(e.setParam("sky", "color", "[0.5, 1, 1]")); });
  ASSERT_TRUE(s.preserved) << s.why;
  Diff d = diff(kText, s.text);
  EXPECT_EQ(d.added,
            std::vector<std::string>{
                "  sky:  {type: Environment, kind: uniform, color: [0.5, 1, 1]}   # a furnace"});
  // A value in a block node, beside its comment.
  s = edited(kText, [](GraphEditor& e) { ok(e.setParam("surf", "kd", "0.7")); });
  d = diff(kText, s.text);
  EXPECT_EQ(d.added, std::vector<std::string>{"    kd: 0.7     # albedo"});
  // A block list stays a block list.
  s = edited(kText, [](GraphEditor& e) { ok(e.setParam("surf", "iso", "[0.25, 0.5]")); });
  EXPECT_NE(s.text.find("    iso:\n      - 0.25\n      - 0.5\n    kd: 0.8     # albedo\n"),
            std::string::npos)
      << s.text;
  // A new parameter goes at the end of its node, in the node's style.
  s = edited(kText, [](GraphEditor& e) {
    ok(e.setParam("cam", "fov", "40"));
    ok(e.setParam("surf", "ks", "0.2"));
  });
  ASSERT_TRUE(s.preserved) << s.why;
  EXPECT_NE(s.text.find("  cam:  {type: Camera,   width: 32, height: 32, fov: 40}\n"),
            std::string::npos)
      << s.text;
  EXPECT_NE(s.text.find("    kd: 0.8     # albedo\n    ks: 0.2\n  hit:"), std::string::npos)
      << s.text;
  // Reset to the default: the key goes, its line with it in a block node.
  s = edited(kText, [](GraphEditor& e) {
    ok(e.resetParam("surf", "kd"));
    ok(e.resetParam("beauty", "diffuse_samples"));
  });
  ASSERT_TRUE(s.preserved) << s.why;
  EXPECT_EQ(s.text.find("albedo"), std::string::npos);
  EXPECT_NE(s.text.find("  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"),
            std::string::npos)
      << s.text;
  // Inputs written before parameters stay where they are.
  s = edited(kText, [](GraphEditor& e) { ok(e.setParam("hit", "refine", "4")); });
  EXPECT_NE(
      s.text.find("  hit: {surfaces: surf, volume: vol, camera: cam, type: FirstHit, refine: 4}"),
      std::string::npos)
      << s.text;
  // Every comment survives every one of these.
  for (const char* c :
       {"# A hand-written graph.", "# the name", "# resources", "# a furnace", "# half"})
    EXPECT_NE(s.text.find(c), std::string::npos) << c;
}

TEST(TextSave, AnAddedNodeIsAppendedInTheFilesStyle) {
  // preview.yaml writes nodes in flow style, one space after the id.
  const std::string text = readFile(STRATA_SOURCE_DIR "/graphs/preview.yaml");
  TextSave s = edited(text, [](GraphEditor& e) {
    ok(e.addNode("AmbientOcclusion", "ao2", {10, 20}));
    ok(e.connect("ao2", "hit", "hit"));
    ok(e.setParam("ao2", "rays", "8"));
  });
  ASSERT_TRUE(s.preserved) << s.why;
  Diff d = diff(text, s.text);
  EXPECT_TRUE(d.removed.empty());
  ASSERT_GE(d.added.size(), 1u);
  EXPECT_EQ(d.added[0], "  ao2: {type: AmbientOcclusion, rays: 8, hit: hit}");
  // Its position comes with it: the file had no editor block, so one is added at the end.
  EXPECT_NE(s.text.find("editor:\n  positions:\n    ao2: [10, 20]\n"), std::string::npos) << s.text;
  // Into a flow positions map, as one more entry.
  s = edited(kText, [](GraphEditor& e) { ok(e.addNode("Camera", "c2", {0, 0})); });
  EXPECT_NE(
      s.text.find("  out: {type: Output, image: comp, path: \"o.exr\"}\n  c2: {type: Camera}\n"),
      std::string::npos)
      << s.text;
  EXPECT_NE(s.text.find("  positions: {vol: [0, 0], cam: [0, 120], c2: [0, 0]}"), std::string::npos)
      << s.text;
  // Where every node's value starts in one column, the new one's does too.
  const std::string aligned =
      "strata: 1\nname: a\nnodes:\n  head:    {type: Volume, procedural: sphere}\n"
      "  cam:     {type: Camera}\n";
  s = edited(aligned, [](GraphEditor& e) { ok(e.addNode("Camera", "c2", {0, 0})); });
  EXPECT_NE(s.text.find("  cam:     {type: Camera}\n  c2:      {type: Camera}\n"),
            std::string::npos)
      << s.text;
  // A file of block nodes gets a block node.
  const std::string block =
      "strata: 1\nname: b\nnodes:\n  cam:\n      type: Camera\n      width: 8\n";
  s = edited(block, [](GraphEditor& e) {
    ok(e.addNode("Camera", "cam2", {0, 0}));
    ok(e.setParam("cam2", "height", "4"));
  });
  ASSERT_TRUE(s.preserved) << s.why;
  EXPECT_NE(s.text.find("  cam2:\n      type: Camera\n      height: 4\n"), std::string::npos)
      << s.text;
}

TEST(TextSave, RemovedRenamedAndRelinkedNodes) {
  TextSave s = edited(kText, [](GraphEditor& e) { ok(e.removeNode("beauty")); });
  ASSERT_TRUE(s.preserved) << s.why;
  EXPECT_EQ(s.text.find("IsoBeauty"), std::string::npos);
  // Its links went with it, and with them the layer list they were all of.
  EXPECT_NE(s.text.find("  comp:\n    type: Composite\n  out:"), std::string::npos) << s.text;
  s = edited(kText, [](GraphEditor& e) { ok(e.renameNode("cam", "camera")); });
  ASSERT_TRUE(s.preserved) << s.why;
  Diff d = diff(kText, s.text);
  EXPECT_EQ(d.added.front(), "  camera:  {type: Camera,   width: 32, height: 32}");
  EXPECT_NE(s.text.find("  hit: {surfaces: surf, volume: vol, camera: camera, type: FirstHit}"),
            std::string::npos)
      << s.text;
  EXPECT_NE(s.text.find("positions: {vol: [0, 0], camera: [0, 120]}"), std::string::npos) << s.text;
  // A layer added to a list: the list again in its style, its entries as they were written.
  s = edited(kText, [](GraphEditor& e) { ok(e.connect("comp", "layers", "hit.mask")); });
  ASSERT_TRUE(s.preserved) << s.why;
  EXPECT_NE(s.text.find("      - {input: beauty.diffuse, gain: 0.5}\n      - beauty.specular\n"
                        "      - hit.mask\n"),
            std::string::npos)
      << s.text;
  // Moving a node on the canvas changes its position and nothing else.
  s = edited(kText, [](GraphEditor& e) { ok(e.moveNode("cam", {40, 120})); });
  d = diff(kText, s.text);
  EXPECT_EQ(d.added, std::vector<std::string>{"  positions: {vol: [0, 0], cam: [40, 120]}"});
}

TEST(TextSave, PositionsTheEditorLaidOutAreNotEdits) {
  // The editor places nodes the file gives no position; saving unchanged adds nothing.
  const std::string text = readFile(STRATA_SOURCE_DIR "/graphs/preview.yaml");
  Graph laidOut = parse(text);
  for (const auto& n : laidOut.nodes) laidOut.editor.push_back({n.id, {1, 2}});
  EXPECT_EQ(saveGraphText(laidOut, reg(), text, &laidOut).text, text);
  // Moving one writes all, so the layout the user saw comes back.
  Graph moved = laidOut;
  moved.editor[0].xy = {50, 60};
  const TextSave s = saveGraphText(moved, reg(), text, &laidOut);
  ASSERT_TRUE(s.preserved) << s.why;
  EXPECT_NE(s.text.find("    head: [50, 60]\n    tf: [1, 2]\n"), std::string::npos) << s.text;
}

TEST(TextSave, WhatCannotBeEditedInPlaceIsRewrittenAndSaysWhy) {
  const std::string anchors =
      "strata: 1\nname: a\nnodes:\n  cam: &c {type: Camera, width: 8}\n  cam2: {type: Camera}\n";
  // yaml-cpp reads the anchor; in-place editing does not handle it.
  Diagnostics dd;
  const Graph g = parseGraph(anchors, "a.yaml", reg(), dd);
  ASSERT_TRUE(dd.ok()) << dd.str();
  const TextSave s = saveGraphText(g, reg(), anchors);
  EXPECT_FALSE(s.preserved);
  EXPECT_NE(s.why.find("anchor"), std::string::npos) << s.why;
  EXPECT_EQ(s.text, saveGraph(g, reg()));
  // Reordered nodes are not something the text can say by small edits.
  Graph r = parse(kText);
  std::swap(r.nodes[0], r.nodes[1]);
  EXPECT_EQ(saveGraphText(r, reg(), kText).why, "nodes were reordered");
}
