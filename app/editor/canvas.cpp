#include "editor/canvas.h"

#include <algorithm>
#include <cmath>

#include "editor/canvas_geometry.h"
#include "editor/canvas_layout.h"
#include "editor/port_style.h"
#include "editor/ui_marks.h"

namespace strata::editor {

namespace {

void bezierPoints(ImVec2 a, ImVec2 b, float zoom, ImVec2 (&c)[4]) {
  const float dx = std::max(40.0f * zoom, std::fabs(b.x - a.x) * 0.5f);
  c[0] = a;
  c[1] = a + ImVec2(dx, 0);
  c[2] = b - ImVec2(dx, 0);
  c[3] = b;
}

ImVec2 bezierAt(const ImVec2 (&c)[4], float t) {
  const float u = 1 - t;
  return c[0] * (u * u * u) + c[1] * (3 * u * u * t) + c[2] * (3 * u * t * t) + c[3] * (t * t * t);
}

void drawLink(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 colour, float thickness, float zoom) {
  ImVec2 c[4];
  bezierPoints(a, b, zoom, c);
  dl->AddBezierCubic(c[0], c[1], c[2], c[3], colour, thickness);
}

}  // namespace

void Canvas::drawGrid(ImDrawList* dl, ImVec2 size) const {
  const float step = 40 * zoom_;
  const ImU32 minor = IM_COL32(60, 60, 66, 255), major = IM_COL32(78, 78, 86, 255);
  const float ox = std::fmod(pan_.x * zoom_, step), oy = std::fmod(pan_.y * zoom_, step);
  int i = int(std::floor(-pan_.x * zoom_ / step));
  for (float x = ox; x < size.x; x += step, ++i)
    dl->AddLine(origin_ + ImVec2(x, 0), origin_ + ImVec2(x, size.y), (i % 5 == 0) ? major : minor);
  i = int(std::floor(-pan_.y * zoom_ / step));
  for (float y = oy; y < size.y; y += step, ++i)
    dl->AddLine(origin_ + ImVec2(0, y), origin_ + ImVec2(size.x, y), (i % 5 == 0) ? major : minor);
}

bool Canvas::hitPin(EditorContext& ctx, ImVec2 mouse, PinHit& hit) const {
  const float r = std::max(kPinRadius * zoom_, 6.0f) + 3;
  for (const auto& n : ctx.edit.graph().nodes) {
    const NodeDecl* d = ctx.reg.find(n.type);
    if (!d || !positions_.count(n.id)) continue;
    const NodeBox box = nodeBox(d, positions_.at(n.id));
    for (size_t i = 0; i < d->outputs.size(); ++i)
      if (length(toScreen(box.outputPin(int(i))) - mouse) <= r) {
        hit = {n.id, d->outputs[i].name, true, int(i)};
        return true;
      }
    for (size_t i = 0; i < d->inputs.size(); ++i)
      if (length(toScreen(box.inputPin(int(i))) - mouse) <= r) {
        hit = {n.id, d->inputs[i].name, false, int(i)};
        return true;
      }
  }
  return false;
}

bool Canvas::hitLink(EditorContext& ctx, ImVec2 mouse, LinkId& hit) const {
  for (const auto& n : ctx.edit.graph().nodes) {
    const NodeDecl* d = ctx.reg.find(n.type);
    if (!d || !positions_.count(n.id)) continue;
    const NodeBox box = nodeBox(d, positions_.at(n.id));
    for (const auto& in : n.inputs) {
      const int ii = [&] {
        for (size_t i = 0; i < d->inputs.size(); ++i)
          if (d->inputs[i].name == in.name) return int(i);
        return -1;
      }();
      if (ii < 0) continue;
      for (size_t li = 0; li < in.links.size(); ++li) {
        const NodeSpec* src = ctx.edit.graph().find(in.links[li].from.node);
        const NodeDecl* sd = src ? ctx.reg.find(src->type) : nullptr;
        if (!sd || !positions_.count(src->id)) continue;
        const int port =
            in.links[li].from.port.empty() ? 0 : sd->outputIndex(in.links[li].from.port);
        if (port < 0) continue;
        ImVec2 c[4];
        bezierPoints(toScreen(nodeBox(sd, positions_.at(src->id)).outputPin(port)),
                     toScreen(box.inputPin(ii)), zoom_, c);
        for (int s = 0; s <= 24; ++s)
          if (length(bezierAt(c, s / 24.0f) - mouse) < 6) {
            hit = {n.id, in.name, int(li)};
            return true;
          }
      }
    }
  }
  return false;
}

std::string Canvas::landingInput(EditorContext& ctx, const std::string& node,
                                 const PinHit* pin) const {
  if (pin && !pin->output && pin->node == node) return pin->port;
  const NodeSpec* n = ctx.edit.graph().find(node);
  const NodeDecl* d = n ? ctx.reg.find(n->type) : nullptr;
  if (!d) return "";
  const std::string from = linkFrom_.node + "." + linkFrom_.port;
  // Prefer an empty input that takes the link, then any that takes it.
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& in : d->inputs)
      if ((pass == 1 || !n->input(in.name) || in.multi) &&
          ctx.edit.canConnect(node, in.name, from).empty())
        return in.name;
  return d->inputs.empty() ? "" : d->inputs.front().name;
}

void Canvas::drawLinks(EditorContext& ctx, ImDrawList* dl) {
  for (const auto& n : ctx.edit.graph().nodes) {
    const NodeDecl* d = ctx.reg.find(n.type);
    if (!d || !positions_.count(n.id)) continue;
    const NodeBox box = nodeBox(d, positions_.at(n.id));
    for (size_t ii = 0; ii < d->inputs.size(); ++ii) {
      const InputSpec* in = n.input(d->inputs[ii].name);
      if (!in) continue;
      for (size_t li = 0; li < in->links.size(); ++li) {
        const auto& link = in->links[li].from;
        const NodeSpec* src = ctx.edit.graph().find(link.node);
        const NodeDecl* sd = src ? ctx.reg.find(src->type) : nullptr;
        if (!sd || !positions_.count(src->id)) continue;
        const int port = link.port.empty() ? 0 : sd->outputIndex(link.port);
        if (port < 0 || port >= int(sd->outputs.size())) continue;
        const bool selected = std::find(selectedLinks_.begin(), selectedLinks_.end(),
                                        LinkId{n.id, in->name, int(li)}) != selectedLinks_.end();
        ImU32 colour = portColor(sd->outputs[port].type);
        // A disabled layer's link is dimmed, so the stack reads at a glance.
        for (const auto& a : in->links[li].attrs)
          if (a.name == "enabled" && std::holds_alternative<bool>(a.value) &&
              !std::get<bool>(a.value))
            colour = (colour & 0x00FFFFFF) | 0x50000000;
        const ImVec2 a = toScreen(nodeBox(sd, positions_.at(src->id)).outputPin(port));
        const ImVec2 b = toScreen(box.inputPin(int(ii)));
        if (selected) drawLink(dl, a, b, IM_COL32(255, 210, 80, 255), 6 * zoom_, zoom_);
        drawLink(dl, a, b, colour, 2.5f * zoom_, zoom_);
        ImVec2 c[4];
        bezierPoints(a, b, zoom_, c);
        const ImVec2 mid = bezierAt(c, 0.5f);
        marks().mark("link:" + n.id + "." + in->name + "." + std::to_string(li), mid - ImVec2(3, 3),
                     mid + ImVec2(3, 3));
      }
    }
  }
}

void Canvas::draw(EditorContext& ctx) {
  const Graph& g = ctx.edit.graph();
  ImGuiIO& io = ImGui::GetIO();
  origin_ = ImGui::GetCursorScreenPos();
  const ImVec2 size = ImGui::GetContentRegionAvail();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(origin_, origin_ + size, true);
  dl->AddRectFilled(origin_, origin_ + size, IM_COL32(32, 32, 36, 255));

  positions_ = nodePositions(g, ctx.reg);
  if (frameRequested_ && !positions_.empty()) {
    ImVec2 lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
    for (const auto& n : g.nodes) {
      const NodeBox box = nodeBox(ctx.reg.find(n.type), positions_[n.id]);
      lo = ImVec2(std::min(lo.x, box.pos.x), std::min(lo.y, box.pos.y));
      hi = ImVec2(std::max(hi.x, box.pos.x + box.size.x), std::max(hi.y, box.pos.y + box.size.y));
    }
    const ImVec2 extent = hi - lo + ImVec2(80, 80);
    zoom_ = std::clamp(std::min(size.x / extent.x, size.y / extent.y), 0.3f, 1.2f);
    pan_ = ImVec2(size.x / zoom_ - (hi.x - lo.x), size.y / zoom_ - (hi.y - lo.y)) * 0.5f - lo;
    frameRequested_ = false;
  }
  const ImVec2 mouse = io.MousePos;
  if (drag_ == Drag::Move) {
    const ImVec2 delta = (mouse - pressMouse_) * (1.0f / zoom_);
    for (const auto& id : ctx.selection)
      if (positions_.count(id)) positions_[id] = positions_[id] + delta;
  }

  ImGui::InvisibleButton("canvas", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  marks().markLastItem("canvas");
  const bool hovered = ImGui::IsItemHovered();

  drawGrid(dl, size);
  drawLinks(ctx, dl);
  for (const auto& n : g.nodes)
    if (!ctx.selection.count(n.id)) drawNode(ctx, dl, n, positions_[n.id]);
  for (const auto& n : g.nodes)
    if (ctx.selection.count(n.id)) drawNode(ctx, dl, n, positions_[n.id]);

  PinHit pin;
  const bool onPin = hovered && hitPin(ctx, mouse, pin);
  std::string onNode;
  if (hovered)
    for (auto it = g.nodes.rbegin(); it != g.nodes.rend(); ++it) {
      const NodeBox box = nodeBox(ctx.reg.find(it->type), positions_[it->id]);
      const ImVec2 a = toScreen(box.pos), b = toScreen(box.pos + box.size);
      if (mouse.x >= a.x && mouse.x <= b.x && mouse.y >= a.y && mouse.y <= b.y) {
        onNode = it->id;
        break;
      }
    }
  if (onPin) onNode = pin.node;  // pins sit on the node's edge, half outside it

  // Zoom about the mouse.
  if (hovered && io.MouseWheel != 0) {
    const ImVec2 before = toWorld(mouse);
    zoom_ = std::clamp(zoom_ * std::pow(1.15f, io.MouseWheel), 0.25f, 3.0f);
    const ImVec2 after = toWorld(mouse);
    pan_ = pan_ + (after - before);
  }

  // Presses start one of the drags.
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    pressMouse_ = mouse;
    const bool additive = io.KeyShift || io.KeyCtrl;
    LinkId link;
    if (onPin && pin.output) {
      drag_ = Drag::Link;
      linkFrom_ = pin;
    } else if (!onNode.empty()) {
      if (additive) {
        if (ctx.selection.count(onNode))
          ctx.selection.erase(onNode);
        else
          ctx.selection.insert(onNode);
        ctx.focus = onNode;
      } else {
        if (!ctx.selection.count(onNode)) {
          ctx.select(onNode);
          selectedLinks_.clear();
        } else {
          ctx.focus = onNode;
          if (ctx.viewNode != onNode) {
            ctx.viewNode = onNode;
            ctx.viewPort.clear();
          }
        }
      }
      if (onPin && !pin.output) ctx.focus = onNode;
      drag_ = Drag::Move;
    } else if (hitLink(ctx, mouse, link)) {
      if (!additive) {
        selectedLinks_.clear();
        ctx.selection.clear();
      }
      selectedLinks_.push_back(link);
      drag_ = Drag::None;
    } else {
      if (!additive) {
        ctx.selection.clear();
        selectedLinks_.clear();
      }
      drag_ = Drag::Box;
    }
  }
  if ((ImGui::IsMouseDragging(ImGuiMouseButton_Middle) ||
       ImGui::IsMouseDragging(ImGuiMouseButton_Right)) &&
      (hovered || drag_ == Drag::Pan)) {
    drag_ = Drag::Pan;
    pan_ = pan_ + io.MouseDelta * (1.0f / zoom_);
  }
  if (drag_ == Drag::Pan && !ImGui::IsMouseDown(ImGuiMouseButton_Middle) &&
      !ImGui::IsMouseDown(ImGuiMouseButton_Right))
    drag_ = Drag::None;
  else if (hovered && drag_ != Drag::Pan && ImGui::IsMouseReleased(ImGuiMouseButton_Right)) {
    popupWorld_ = toWorld(mouse);
    if (!onNode.empty()) {
      menuNode_ = onNode;
      ImGui::OpenPopup("node-menu");
    } else {
      ImGui::OpenPopup("add-node");
    }
  }

  if (drag_ == Drag::Link) {
    const NodeSpec* src = g.find(linkFrom_.node);
    const NodeDecl* sd = src ? ctx.reg.find(src->type) : nullptr;
    if (!sd) {
      drag_ = Drag::None;
    } else {
      const ImVec2 a = toScreen(nodeBox(sd, positions_[src->id]).outputPin(linkFrom_.index));
      std::string why, target;
      if (!onNode.empty() && !(onPin && pin.output)) {
        const std::string input = landingInput(ctx, onNode, onPin ? &pin : nullptr);
        target = onNode + "." + input;
        why = input.empty()
                  ? onNode + " has no inputs"
                  : ctx.edit.canConnect(onNode, input, linkFrom_.node + "." + linkFrom_.port);
      }
      const ImU32 colour = target.empty() ? portColor(sd->outputs[linkFrom_.index].type)
                           : why.empty()  ? IM_COL32(110, 230, 110, 255)
                                          : IM_COL32(240, 80, 70, 255);
      drawLink(dl, a, mouse, colour, 3 * zoom_, zoom_);
      if (!target.empty())
        ImGui::SetTooltip("%s", why.empty() ? ("link to " + target).c_str() : why.c_str());
      if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
        const std::string from = linkFrom_.node + "." + linkFrom_.port;
        if (!target.empty()) {
          if (why.empty()) {
            if (ctx.ok(ctx.edit.connect(onNode, target.substr(onNode.size() + 1), from)))
              ctx.log.info("linked " + from + " -> " + target);
          } else {
            ctx.log.error("cannot link " + from + " -> " + target + ": " + why);
          }
        } else if (hovered) {
          popupWorld_ = toWorld(mouse);
          ImGui::OpenPopup("fit-node");
        }
        drag_ = Drag::None;
      }
    }
  } else if (drag_ == Drag::Move && ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    const ImVec2 delta = (mouse - pressMouse_) * (1.0f / zoom_);
    if (std::fabs(delta.x) + std::fabs(delta.y) > 0.5f) {
      ctx.edit.beginGroup();
      for (const auto& id : ctx.selection)
        if (positions_.count(id))
          ctx.ok(
              ctx.edit.moveNode(id, {std::round(positions_[id].x), std::round(positions_[id].y)}));
      ctx.edit.endGroup();
    }
    drag_ = Drag::None;
  } else if (drag_ == Drag::Box) {
    const ImVec2 lo(std::min(pressMouse_.x, mouse.x), std::min(pressMouse_.y, mouse.y));
    const ImVec2 hi(std::max(pressMouse_.x, mouse.x), std::max(pressMouse_.y, mouse.y));
    dl->AddRectFilled(lo, hi, IM_COL32(90, 140, 220, 50));
    dl->AddRect(lo, hi, IM_COL32(110, 160, 240, 200));
    if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
      if (hi.x - lo.x > 3 || hi.y - lo.y > 3) {
        for (const auto& n : g.nodes) {
          const NodeBox box = nodeBox(ctx.reg.find(n.type), positions_[n.id]);
          const ImVec2 a = toScreen(box.pos), b = toScreen(box.pos + box.size);
          if (a.x < hi.x && b.x > lo.x && a.y < hi.y && b.y > lo.y) ctx.selection.insert(n.id);
        }
        if (ctx.selection.size() == 1) ctx.select(*ctx.selection.begin());
      }
      drag_ = Drag::None;
    }
  }

  // Hover help: a pin's type and doc, a node's error.
  if (drag_ == Drag::None && hovered) {
    if (onPin) {
      const NodeDecl* d = ctx.reg.find(g.find(pin.node)->type);
      if (pin.output)
        ImGui::SetTooltip("%s.%s: %s\n%s", pin.node.c_str(), pin.port.c_str(),
                          toString(d->outputs[pin.index].type), d->outputs[pin.index].doc.c_str());
      else {
        std::string types;
        for (PortType t : d->inputs[pin.index].accepts)
          types += std::string(types.empty() ? "" : " or ") + toString(t);
        ImGui::SetTooltip("%s.%s takes %s%s\n%s", pin.node.c_str(), pin.port.c_str(), types.c_str(),
                          d->inputs[pin.index].multi ? " (a list)" : "",
                          d->inputs[pin.index].doc.c_str());
      }
    } else if (!onNode.empty()) {
      const NodeStatus* st = ctx.live.status(onNode);
      if (st && !st->error.empty())
        ImGui::SetTooltip("%s", st->error.c_str());
      else if (st && !st->waitingOn.empty())
        ImGui::SetTooltip("waits for '%s', which fails", st->waitingOn.c_str());
    }
  }

  // Keys act on the canvas while the mouse is over it and no text field has the keyboard.
  if (hovered && !io.WantTextInput) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Delete)) ||
        ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Backspace)))
      deleteSelection(ctx);
  }

  addNodeMenu(ctx);
  fitNodeMenu(ctx);
  nodeMenu(ctx);
  dl->PopClipRect();
}

}  // namespace strata::editor
