#include "editor/viewport.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "editor/param_widgets.h"
#include "editor/ui_marks.h"
#include "graph/param_view.h"

namespace strata::editor {

bool Viewport::resolveView(EditorContext& ctx, std::string& node, std::string& port,
                           PortType& type) const {
  node = ctx.viewNode;
  port = ctx.viewPort;
  const NodeSpec* n = ctx.edit.graph().find(node);
  const NodeDecl* d = n ? ctx.reg.find(n->type) : nullptr;
  if (!d) return false;
  if (d->outputs.empty()) {  // an Output node: show its image
    const InputSpec* in = n->input("image");
    if (!in || in->links.empty()) return false;
    node = in->links.front().from.node;
    port = in->links.front().from.port;
    n = ctx.edit.graph().find(node);
    d = n ? ctx.reg.find(n->type) : nullptr;
    if (!d || d->outputs.empty()) return false;
  }
  const int i = port.empty() ? 0 : d->outputIndex(port);
  if (i < 0) return false;
  port = d->outputs[i].name;
  type = d->outputs[i].type;
  return true;
}

std::string Viewport::cameraFor(EditorContext& ctx, const std::string& node) const {
  // The camera upstream of the view; else the graph's first.
  std::vector<std::string> stack{node};
  std::set<std::string> seen;
  while (!stack.empty()) {
    const std::string id = stack.back();
    stack.pop_back();
    const NodeSpec* n = ctx.edit.graph().find(id);
    if (!n || !seen.insert(id).second) continue;
    if (n->type == "Camera") return id;
    for (const auto& in : n->inputs)
      for (const auto& c : in.links) stack.insert(stack.begin(), c.from.node);  // breadth first
  }
  for (const auto& n : ctx.edit.graph().nodes)
    if (n.type == "Camera") return n.id;
  return "";
}

void Viewport::refresh(EditorContext& ctx) {
  std::string node, port;
  PortType type{};
  const bool resolved = resolveView(ctx, node, port, type);
  auto r = resolved ? ctx.live.output(node, port) : nullptr;
  if (r && hasImage_ && shown_.lock() == r && shownType_ == type && shownExposure_ == exposure)
    return;
  hasImage_ = false;
  description_.clear();
  shown_.reset();
  if (!resolved) {
    description_ = ctx.viewNode.empty() ? "select a node to see its output"
                                        : "'" + ctx.viewNode + "' has nothing to show";
    return;
  }
  if (!r) {
    const NodeStatus* st = ctx.live.status(node);
    description_ = st && !st->error.empty()       ? node + " failed: " + st->error
                   : st && !st->waitingOn.empty() ? node + " waits for " + st->waitingOn
                                                  : "rendering " + node + "." + port + " ...";
    return;
  }
  try {
    hasImage_ = display_.update(*r, type, exposure, description_);
    shown_ = r;
    shownType_ = type;
    shownExposure_ = exposure;
  } catch (const std::exception& e) {
    description_ = e.what();
  }
}

void Viewport::draw(EditorContext& ctx) {
  std::string node, port;
  PortType type{};
  const bool have = resolveView(ctx, node, port, type);

  // Port choice for the viewed node.
  const NodeSpec* vn = ctx.edit.graph().find(ctx.viewNode);
  const NodeDecl* vd = vn ? ctx.reg.find(vn->type) : nullptr;
  ImGui::SetNextItemWidth(220);
  const std::string label = have ? node + "." + port : "(nothing)";
  if (ImGui::BeginCombo("##port", label.c_str())) {
    if (vd)
      for (const auto& o : vd->outputs) {
        const bool chosen = ImGui::Selectable((vn->id + "." + o.name).c_str(), o.name == port);
        marks().markLastItem("menu:port." + o.name);
        if (chosen) ctx.viewPort = o.name;
      }
    ImGui::EndCombo();
  }
  marks().markLastItem("viewport.port");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(140);
  ImGui::SliderFloat("exposure", &exposure, -8, 8, "%.1f stops");
  marks().markLastItem("viewport.exposure");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  const char* scales[] = {"full", "1/2", "1/4", "1/8"};
  int scale = divisor >= 8 ? 3 : divisor >= 4 ? 2 : divisor >= 2 ? 1 : 0;
  if (ImGui::Combo("size", &scale, scales, 4)) divisor = 1 << scale;
  marks().markLastItem("viewport.size");
  ImGui::SameLine();
  ImGui::Checkbox("denoised", &ctx.live.denoise);
  marks().markLastItem("viewport.denoised");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "show every stochastic layer through a Denoise (guided by its hit bundle) while it "
        "refines; nothing in the graph changes");

  // Status: estimate size and cost.
  std::string status;
  if (have) {
    const NodeDecl* d = ctx.reg.find(ctx.edit.graph().find(node)->type);
    if (d && d->stochastic) status += std::to_string(ctx.live.frames(node)) + " passes · ";
    int64_t perFrame = 0;
    std::string detail;
    for (const auto& [k, v] : ctx.live.samplesPerFrame())
      if (k.rfind(node + ".", 0) == 0) {
        detail +=
            (detail.empty() ? "" : ", ") + k.substr(node.size() + 1) + " " + std::to_string(v);
        perFrame += v;
      }
    if (!detail.empty()) status += detail + " per pass · ";
    if (const NodeStatus* st = ctx.live.status(node); st && st->gpuMs >= 0) {
      char buf[48];
      std::snprintf(buf, sizeof buf, "%.2f ms GPU", st->gpuMs);
      status += buf;
    } else if (status.size() >= 3) {
      status.resize(status.size() - std::string(" · ").size());
    }
    status += std::string(status.empty() ? "" : " · ") + "last update ran " +
              std::to_string(ctx.live.executedLastRun()) + " node(s)";
  }
  // Stop: abandons the frame in progress and pauses refinement; Go on renders again.
  if (ctx.live.stopped()) {
    if (ImGui::Button("Go on")) ctx.live.go();
    marks().markLastItem("viewport.go");
  } else {
    if (ImGui::Button("Stop")) ctx.live.stop();
    marks().markLastItem("viewport.stop");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "stop rendering: the pass in progress is dropped, the last finished "
          "one stays on screen");
  }
  ImGui::SameLine();
  ImGui::TextDisabled("%s", status.c_str());

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (!hasImage_) {
    ImGui::InvisibleButton("viewport-image",
                           ImVec2(std::max(avail.x, 1.0f), std::max(avail.y, 1.0f)));
    marks().markLastItem("viewport.image");
    const ImVec2 at = ImGui::GetItemRectMin();
    ImGui::GetWindowDrawList()->AddText(ImVec2(at.x + 10, at.y + 10), IM_COL32(200, 200, 200, 255),
                                        description_.c_str());
    return;
  }
  const float aspect = float(display_.width()) / float(std::max(1, display_.height()));
  ImVec2 size = avail;
  if (size.x / std::max(size.y, 1.0f) > aspect)
    size.x = size.y * aspect;
  else
    size.y = size.x / aspect;
  const ImVec2 cursor = ImGui::GetCursorPos();
  ImGui::SetCursorPos(ImVec2(cursor.x + (avail.x - size.x) * 0.5f, cursor.y));
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(display_.texture())), size);
  marks().markLastItem("viewport.image");
  const ImVec2 imageMin = ImGui::GetItemRectMin();
  const std::string cam = cameraFor(ctx, node);
  // The cuts' handles first: a press on one is the handle's, anywhere else the orbit's.
  if (!cam.empty()) cuts_.draw(ctx, cam, imageMin, size);
  ImGui::SetCursorPos(ImVec2(cursor.x + (avail.x - size.x) * 0.5f, cursor.y));
  ImGui::InvisibleButton("orbit", size);
  const bool active = ImGui::IsItemActive();

  // Orbit and zoom the camera that feeds the view.
  if (cam.empty()) return;
  const NodeSpec* c = ctx.edit.graph().find(cam);
  const ParamView p(ctx.reg.find("Camera")->params, c->params);
  ImGuiIO& io = ImGui::GetIO();
  if (active && !orbiting_) {
    orbiting_ = true;
    ctx.edit.beginGroup();
  }
  if (active && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
    double az = p.number("azimuth") - io.MouseDelta.x * 0.4;
    az = std::fmod(az, 360.0);
    const double el = std::clamp(p.number("elevation") + io.MouseDelta.y * 0.4, -89.0, 89.0);
    ctx.ok(ctx.edit.setParam(cam, "azimuth", yamlNumber(az)));
    ctx.ok(ctx.edit.setParam(cam, "elevation", yamlNumber(el)));
  }
  if (!active && orbiting_) {
    orbiting_ = false;
    ctx.edit.endGroup();
    ctx.edit.sealStep();
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0) {
    const double dist = std::max(0.05, p.number("distance") * std::pow(0.9, io.MouseWheel));
    ctx.ok(ctx.edit.setParam(cam, "distance", yamlNumber(dist)));
  }
  if (ImGui::IsItemHovered() && !active)
    ImGui::SetTooltip("drag: orbit '%s'   wheel: closer / farther", cam.c_str());
}

}  // namespace strata::editor
