#include "editor/cut_overlay.h"

#include "cut/cut_view.h"
#include "editor/param_widgets.h"
#include "editor/ui_marks.h"
#include "exec/resources.h"
#include "graph/param_view.h"

namespace strata::editor {

namespace {

cut::ViewCamera viewCamera(const CameraResource& c) {
  cut::ViewCamera v;
  v.position = glm::dvec3(c.position);
  v.forward = glm::dvec3(c.forward);
  v.right = glm::dvec3(c.right);
  v.up = glm::dvec3(c.up);
  v.tanHalfFov = std::tan(glm::radians(double(c.fovYDeg)) * 0.5);
  v.width = c.width;
  v.height = c.height;
  return v;
}

std::string vectorText(const glm::dvec3& v) {
  std::string text = "[";  // appended: GCC 12 warns (-Wrestrict, falsely) on "[" + string&&
  text.append(yamlNumber(v.x)).append(", ").append(yamlNumber(v.y)).append(", ");
  return text.append(yamlNumber(v.z)).append("]");
}

}  // namespace

void CutOverlay::draw(EditorContext& ctx, const std::string& camera, ImVec2 imageMin,
                      ImVec2 imageSize) {
  auto cam = std::dynamic_pointer_cast<const CameraResource>(ctx.live.output(camera, "camera"));
  if (!cam || cam->width <= 0 || cam->height <= 0) return;
  const cut::ViewCamera view = viewCamera(*cam);
  const ImVec2 scale(imageSize.x / float(cam->width), imageSize.y / float(cam->height));
  auto toScreen = [&](const glm::dvec2& p) {
    return ImVec2(imageMin.x + float(p.x) * scale.x, imageMin.y + float(p.y) * scale.y);
  };
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->PushClipRect(imageMin, ImVec2(imageMin.x + imageSize.x, imageMin.y + imageSize.y), true);
  ImGuiIO& io = ImGui::GetIO();
  bool held = false;
  for (const NodeSpec& n : ctx.edit.graph().nodes) {
    if (n.type != "Cutaway") continue;
    auto vol = std::dynamic_pointer_cast<const VolumeResource>(ctx.live.output(n.id, "volume"));
    const InputSpec* cuts = n.input("cuts");
    if (!vol || !vol->cut || vol->cut->groups.empty() || !cuts) continue;
    // This Cutaway's group is the last one (those before it came from Cutaways upstream).
    const cut::Group& group = vol->cut->groups.back();
    if (group.shapes.size() != cuts->links.size()) continue;  // still rendering an older graph
    for (size_t i = 0; i < cuts->links.size(); ++i) {
      const std::string& id = cuts->links[i].from.node;
      const NodeSpec* shapeNode = ctx.edit.graph().find(id);
      const NodeDecl* decl = shapeNode ? ctx.reg.find(shapeNode->type) : nullptr;
      if (!decl) continue;
      const ParamView params(decl->params, shapeNode->params);
      const cut::Shape& shape = group.shapes[i];
      const bool focused = ctx.focus == id || ctx.focus == n.id;
      const ImU32 line = focused ? IM_COL32(255, 110, 90, 255) : IM_COL32(235, 70, 70, 170);
      for (const auto& [a, b] : cut::outline(shape, vol->box())) {
        glm::dvec2 pa, pb;
        if (cut::project(view, a, pa) && cut::project(view, b, pb))
          draw->AddLine(toScreen(pa), toScreen(pb), line, focused ? 2.0f : 1.2f);
      }
      const bool inBox = params.text("space") != "world";
      for (const cut::Handle& h : cut::handles(shape, vol->box(), inBox)) {
        glm::dvec2 at;
        if (!cut::project(view, h.at, at)) continue;
        const ImVec2 c = toScreen(at);
        const std::string mark = "cut:" + id + "." + h.name();
        ImGui::SetCursorScreenPos(ImVec2(c.x - 6, c.y - 6));
        ImGui::InvisibleButton(mark.c_str(), ImVec2(12, 12));
        marks().markLastItem(mark);
        const bool active = ImGui::IsItemActive(), hovered = ImGui::IsItemHovered();
        draw->AddRectFilled(ImVec2(c.x - 4, c.y - 4), ImVec2(c.x + 4, c.y + 4),
                            active || hovered ? IM_COL32(255, 255, 255, 255) : line);
        if (hovered && !active)
          ImGui::SetTooltip("drag: move '%s' %s", id.c_str(), h.name().c_str());
        if (!active) continue;
        held = true;
        if (dragging_ != mark) {
          dragging_ = mark;
          ctx.edit.beginGroup();
        }
        if (io.MouseDelta.x == 0 && io.MouseDelta.y == 0) continue;
        const glm::dvec2 delta(io.MouseDelta.x / scale.x, io.MouseDelta.y / scale.y);
        const double change = h.perWorld * cut::dragDistance(view, h, delta);
        if (h.component < 0) {
          ctx.ok(ctx.edit.setParam(id, h.param, yamlNumber(params.number(h.param) + change)));
        } else {
          glm::dvec3 v(params.vec3(h.param));
          v[h.component] += change;
          ctx.ok(ctx.edit.setParam(id, h.param, vectorText(v)));
        }
      }
    }
  }
  draw->PopClipRect();
  if (!held && !dragging_.empty()) {
    dragging_.clear();
    ctx.edit.endGroup();
    ctx.edit.sealStep();
  }
}

}  // namespace strata::editor
