#pragma once
// The node canvas, drawn on ImGui's draw lists: pan (middle or right drag), zoom (wheel), a grid,
// nodes with typed pins, links as curves. Drag from an output to an input to link (the pin
// refuses, with the reason as a tooltip, when the link cannot be); drop on empty canvas to add
// a node that fits; click, shift/ctrl-click or box-drag to select; Delete removes.
#include <imgui.h>

#include <map>
#include <string>
#include <vector>

#include "editor/editor_context.h"

namespace strata::editor {

struct LinkId {
  std::string node, input;
  int index = 0;
  bool operator==(const LinkId&) const = default;
};

class Canvas {
 public:
  void draw(EditorContext& ctx);  // inside the canvas window
  void frameAll() { frameRequested_ = true; }
  void deleteSelection(EditorContext& ctx);

 private:
  enum class Drag { None, Pan, Move, Link, Box };
  struct PinHit {
    std::string node, port;
    bool output = false;
    int index = 0;
  };

  ImVec2 toScreen(ImVec2 world) const {
    return {origin_.x + (world.x + pan_.x) * zoom_, origin_.y + (world.y + pan_.y) * zoom_};
  }
  ImVec2 toWorld(ImVec2 screen) const {
    return {(screen.x - origin_.x) / zoom_ - pan_.x, (screen.y - origin_.y) / zoom_ - pan_.y};
  }
  void drawGrid(ImDrawList* dl, ImVec2 size) const;
  void drawNode(EditorContext& ctx, ImDrawList* dl, const NodeSpec& n, ImVec2 pos);
  void drawLinks(EditorContext& ctx, ImDrawList* dl);
  bool hitPin(EditorContext& ctx, ImVec2 mouse, PinHit& hit) const;
  bool hitLink(EditorContext& ctx, ImVec2 mouse, LinkId& hit) const;
  // The input of `node` a dragged link would land on: the pin under the mouse, or the first
  // input that takes the link's type when dropped on the node's body.
  std::string landingInput(EditorContext& ctx, const std::string& node, const PinHit* pin) const;
  void addNodeMenu(EditorContext& ctx);
  void fitNodeMenu(EditorContext& ctx);
  void nodeMenu(EditorContext& ctx);

  ImVec2 origin_{0, 0}, pan_{0, 0};
  float zoom_ = 1;
  bool frameRequested_ = true;
  std::map<std::string, ImVec2> positions_;  // this frame's, drag offsets applied
  Drag drag_ = Drag::None;
  ImVec2 pressMouse_{0, 0};
  PinHit linkFrom_;
  std::vector<LinkId> selectedLinks_;
  ImVec2 popupWorld_{0, 0};
  std::string menuNode_;
};

}  // namespace strata::editor
