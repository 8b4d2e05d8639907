#include "editor/canvas_layout.h"

#include <algorithm>
#include <functional>

namespace strata::editor {

NodeBox nodeBox(const NodeDecl* decl, ImVec2 pos) {
  const size_t rows = decl ? std::max(decl->inputs.size(), decl->outputs.size()) : 0;
  return {pos,
          {kNodeWidth,
           kTitleHeight + kRowHeight * float(std::max<size_t>(rows, 1)) + 6 + kFooterHeight}};
}

std::map<std::string, ImVec2> nodePositions(const Graph& g, const Registry& reg) {
  std::map<std::string, ImVec2> pos;
  for (const auto& p : g.editor)
    if (g.find(p.node)) pos[p.node] = ImVec2(float(p.xy[0]), float(p.xy[1]));
  if (pos.size() == g.nodes.size()) return pos;

  std::map<std::string, int> depth;
  std::function<int(const NodeSpec&, int)> depthOf = [&](const NodeSpec& n, int guard) -> int {
    if (const auto it = depth.find(n.id); it != depth.end()) return it->second;
    int d = 0;
    if (guard < 64)
      for (const auto& in : n.inputs)
        for (const auto& c : in.links)
          if (const NodeSpec* src = g.find(c.from.node))
            d = std::max(d, depthOf(*src, guard + 1) + 1);
    depth[n.id] = d;
    return d;
  };
  std::map<int, float> columnBottom;
  // Nodes the file places count for the columns' fill, so new ones go below them.
  for (const auto& n : g.nodes) {
    const int d = depthOf(n, 0);
    if (const auto it = pos.find(n.id); it != pos.end())
      columnBottom[d] =
          std::max(columnBottom[d], it->second.y + nodeBox(reg.find(n.type), {}).size.y);
  }
  for (const auto& n : g.nodes) {
    if (pos.count(n.id)) continue;
    const int d = depth[n.id];
    const float y = columnBottom.count(d) ? columnBottom[d] + 30 : 40;
    pos[n.id] = ImVec2(40 + d * 250.0f, y);
    columnBottom[d] = y + nodeBox(reg.find(n.type), {}).size.y;
  }
  return pos;
}

void fillMissingPositions(Graph& g, const Registry& reg) {
  const auto pos = nodePositions(g, reg);
  for (const auto& n : g.nodes)
    if (std::none_of(g.editor.begin(), g.editor.end(), [&](auto& p) { return p.node == n.id; }))
      g.editor.push_back({n.id, {pos.at(n.id).x, pos.at(n.id).y}});
}

}  // namespace strata::editor
