// The canvas's edits by menu and key: deleting the selection, the palette of every registered
// node type (right-click), the node types that take a dragged link's type (dropped on empty
// canvas), and a node's own menu. Split from canvas.cpp, which draws and hit-tests.
#include "editor/canvas.h"

#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>

#include "editor/ui_marks.h"

namespace strata::editor {

void Canvas::deleteSelection(EditorContext& ctx) {
  if (ctx.selection.empty() && selectedLinks_.empty()) return;
  ctx.edit.beginGroup();
  // Highest link index first, so the remaining indices stay valid.
  std::sort(selectedLinks_.begin(), selectedLinks_.end(),
            [](const LinkId& a, const LinkId& b) { return a.index > b.index; });
  for (const auto& l : selectedLinks_) ctx.ok(ctx.edit.disconnect(l.node, l.input, l.index));
  for (const auto& id : ctx.selection) ctx.ok(ctx.edit.removeNode(id));
  ctx.edit.endGroup();
  ctx.log.info("deleted " + std::to_string(ctx.selection.size()) + " node(s), " +
               std::to_string(selectedLinks_.size()) + " link(s)");
  selectedLinks_.clear();
  ctx.selection.clear();
  ctx.focus.clear();
}

void Canvas::addNodeMenu(EditorContext& ctx) {
  if (!ImGui::BeginPopup("add-node")) return;
  static std::string filter;
  if (ImGui::IsWindowAppearing()) {
    filter.clear();
    ImGui::SetKeyboardFocusHere();
  }
  ImGui::SetNextItemWidth(200);
  ImGui::InputTextWithHint("##filter", "filter", &filter);
  for (NodeCategory cat : {NodeCategory::Resource, NodeCategory::Pass, NodeCategory::Output}) {
    ImGui::Separator();
    ImGui::TextDisabled(cat == NodeCategory::Resource ? "resources"
                        : cat == NodeCategory::Pass   ? "passes"
                                                      : "outputs");
    for (const auto& type : ctx.reg.typeNames()) {
      const NodeDecl* d = ctx.reg.find(type);
      if (d->category != cat) continue;
      std::string lower = type, f = filter;
      for (auto& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
      for (auto& c : f) c = char(std::tolower(static_cast<unsigned char>(c)));
      if (!f.empty() && lower.find(f) == std::string::npos) continue;
      const bool chosen = ImGui::Selectable(type.c_str());
      marks().markLastItem("menu:add." + type);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", d->doc.c_str());
      if (chosen) {
        const std::string id = ctx.edit.freshId(type);
        if (ctx.ok(ctx.edit.addNode(type, id, {popupWorld_.x, popupWorld_.y}))) {
          ctx.select(id);
          ctx.log.info("added " + type + " '" + id + "'");
        }
      }
    }
  }
  ImGui::EndPopup();
}

void Canvas::fitNodeMenu(EditorContext& ctx) {
  if (!ImGui::BeginPopup("fit-node")) return;
  const NodeSpec* src = ctx.edit.graph().find(linkFrom_.node);
  const NodeDecl* sd = src ? ctx.reg.find(src->type) : nullptr;
  const OutputDecl* out = sd ? sd->output(linkFrom_.port) : nullptr;
  if (!out) {
    ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    return;
  }
  ImGui::TextDisabled("nodes that take %s", toString(out->type));
  ImGui::Separator();
  for (const auto& type : ctx.reg.typeNames()) {
    const NodeDecl* d = ctx.reg.find(type);
    for (const auto& in : d->inputs) {
      if (!in.accepts_(out->type)) continue;
      const std::string label = type + "." + in.name;
      const bool chosen = ImGui::Selectable(label.c_str());
      marks().markLastItem("menu:fit." + label);
      if (chosen) {
        const std::string id = ctx.edit.freshId(type);
        ctx.edit.beginGroup();
        if (ctx.ok(ctx.edit.addNode(type, id, {popupWorld_.x, popupWorld_.y})) &&
            ctx.ok(ctx.edit.connect(id, in.name, linkFrom_.node + "." + linkFrom_.port))) {
          ctx.select(id);
          ctx.log.info("added " + type + " '" + id + "' fed by " + linkFrom_.node + "." +
                       linkFrom_.port);
        }
        ctx.edit.endGroup();
      }
    }
  }
  ImGui::EndPopup();
}

void Canvas::nodeMenu(EditorContext& ctx) {
  if (!ImGui::BeginPopup("node-menu")) return;
  ImGui::TextDisabled("%s", menuNode_.c_str());
  if (ImGui::MenuItem("View in viewport")) ctx.select(menuNode_);
  marks().markLastItem("menu:node.view");
  if (ImGui::MenuItem("Delete", "Del")) {
    ctx.selection = {menuNode_};
    deleteSelection(ctx);
  }
  marks().markLastItem("menu:node.delete");
  ImGui::EndPopup();
}

}  // namespace strata::editor
