#include "editor/inspector_keys.h"

#include <imgui.h>

#include <cmath>

#include "editor/param_widgets.h"
#include "editor/ui_marks.h"
#include "graph/animation_edit.h"
#include "graph/param_view.h"

namespace strata::editor {

namespace {

const char* kPoseParams[] = {"azimuth", "elevation", "distance", "target"};

bool isPoseParam(const std::string& p) {
  for (const char* q : kPoseParams)
    if (p == q) return true;
  return false;
}

// The pose as the current frame shows it, with `param` set to `yamlValue`.
std::vector<std::pair<std::string, std::string>> poseValues(const EditorContext& ctx,
                                                            const std::string& camera,
                                                            const std::string& param,
                                                            const std::string& yamlValue) {
  const Graph& g = ctx.shown ? *ctx.shown : ctx.edit.graph();
  const NodeSpec* cam = g.find(camera);
  const NodeDecl* d = cam ? ctx.reg.find(cam->type) : nullptr;
  std::vector<std::pair<std::string, std::string>> out;
  if (!d) return out;
  const ParamView view(d->params, cam->params);
  for (const char* q : kPoseParams) {
    if (q == param) {
      out.emplace_back(q, yamlValue);
      continue;
    }
    const ParamDecl* pd = d->param(q);
    if (pd) out.emplace_back(q, toYaml(view.get(q)));
  }
  return out;
}

}  // namespace

KeyState keyState(const EditorContext& ctx, const GraphEditor::Target& t,
                  const std::string& newName) {
  KeyState k;
  const Graph& g = ctx.edit.graph();
  const NodeSpec* n = g.find(t.node);
  if (n && n->type == "Camera" && t.input.empty() && isPoseParam(t.param) && g.animation)
    for (const auto& p : g.animation->poses)
      if (p.camera == t.node) k.camera = t.node;
  k.track = !k.camera.empty() ? t.node + ".pose" : ctx.edit.trackFor(t);
  k.animated = !k.track.empty();
  if (!k.animated) k.track = newName;
  for (const auto& key : trackKeys(g, k.track))
    if (std::llround(key.frame) == ctx.frame) k.onFrame = true;
  return k;
}

bool keyButton(const KeyState& k, const std::string& mark) {
  const ImVec4 colour = k.animated ? ImVec4(1.0f, 0.8f, 0.25f, 1) : ImVec4(0.6f, 0.6f, 0.65f, 1);
  ImGui::PushStyleColor(ImGuiCol_Text, colour);
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0, 0, 0, 0));
  const bool clicked = ImGui::SmallButton(((k.onFrame ? "\u25C6##" : "\u25C7##") + mark).c_str());
  ImGui::PopStyleColor(2);
  marks().markLastItem(mark);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("%s", k.onFrame ? ("remove the key of " + k.track + " on this frame").c_str()
                            : k.animated ? ("key " + k.track + " on this frame").c_str()
                                         : ("animate: key " + k.track + " on this frame").c_str());
  return clicked;
}

void toggleKey(EditorContext& ctx, const KeyState& k, const std::string& param,
               const std::string& yamlValue) {
  if (k.onFrame) {
    if (ctx.ok(ctx.edit.removeKey(k.track, ctx.frame)))
      ctx.log.info("key " + k.track + " @ " + std::to_string(ctx.frame) + " removed");
    return;
  }
  const std::string e =
      !k.camera.empty()
          ? ctx.edit.setPoseKey(k.camera, ctx.frame, poseValues(ctx, k.camera, param, yamlValue))
          : ctx.edit.setKey(k.track, ctx.frame, yamlValue);
  ctx.edit.sealStep();
  if (ctx.ok(e)) ctx.log.info("key " + k.track + " @ " + std::to_string(ctx.frame));
}

void setKeyedValue(EditorContext& ctx, const KeyState& k, const std::string& param,
                   const std::string& yamlValue) {
  ctx.ok(!k.camera.empty()
             ? ctx.edit.setPoseKey(k.camera, ctx.frame, poseValues(ctx, k.camera, param, yamlValue))
             : ctx.edit.setKey(k.track, ctx.frame, yamlValue));
}

}  // namespace strata::editor
