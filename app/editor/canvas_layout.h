#pragma once
// Node geometry in canvas (world) units, and a first layout for nodes the file gives no place:
// columns by depth in the graph, so sources sit left of the passes that read them.
#include <imgui.h>

#include <map>
#include <string>

#include "graph/graph.h"
#include "graph/registry.h"

namespace strata::editor {

constexpr float kNodeWidth = 200, kTitleHeight = 24, kRowHeight = 20, kFooterHeight = 20;
constexpr float kPinRadius = 6;

struct NodeBox {
  ImVec2 pos, size;  // world units
  ImVec2 inputPin(int i) const { return {pos.x, pos.y + kTitleHeight + kRowHeight * (i + 0.5f)}; }
  ImVec2 outputPin(int i) const {
    return {pos.x + size.x, pos.y + kTitleHeight + kRowHeight * (i + 0.5f)};
  }
};

NodeBox nodeBox(const NodeDecl* decl, ImVec2 pos);

// Positions for every node: the editor block's, then a layered layout for the others.
std::map<std::string, ImVec2> nodePositions(const Graph& g, const Registry& reg);

// Gives every node without a position one from the layout (done on load, not an edit).
void fillMissingPositions(Graph& g, const Registry& reg);

}  // namespace strata::editor
