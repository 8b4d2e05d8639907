#include "editor/inspector.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include "editor/inspector_keys.h"
#include "editor/param_widgets.h"
#include "editor/ui_marks.h"
#include "graph/param_view.h"

namespace strata::editor {

namespace {

// The value a widget shows: what the file says, else the declared default.
Value shownValue(const ParamDecl& d, const std::vector<ParamSpec>& written) {
  for (const auto& p : written)
    if (p.name == d.name) return p.value;
  return d.def;
}

bool isWritten(const ParamDecl& d, const std::vector<ParamSpec>& written) {
  for (const auto& p : written)
    if (p.name == d.name) return true;
  return false;
}

std::string linkText(const Connection& c) {
  return c.from.text();
}

// What the shot can key: numbers, vectors and colours.
bool keyable(const ParamDecl& d) {
  return d.type == ParamType::Float || d.type == ParamType::Int || d.type == ParamType::Vec3 ||
         d.type == ParamType::Color;
}

// The name a first key gives link `i` of node.input's attribute: by its source, which follows
// the layer when the stack is reordered, unless two links share that source.
std::string linkTrackName(const NodeSpec& n, const InputSpec& in, int i, const std::string& attr) {
  int same = 0;
  for (const auto& c : in.links) same += c.from.text() == in.links[i].from.text();
  // (Appended piece by piece: GCC 12 warns falsely on "[" + a temporary string.)
  std::string name = n.id;
  name.append(".").append(in.name);
  if (same == 1)
    name.append("[").append(in.links[i].from.text()).append("]");
  else
    name.append(".").append(std::to_string(i));
  return name.append(".").append(attr);
}

}  // namespace

std::vector<std::string> Inspector::candidates(EditorContext& ctx, const std::string& node,
                                               const std::string& input) const {
  std::vector<std::string> out;
  for (const auto& src : ctx.edit.graph().nodes) {
    const NodeDecl* sd = ctx.reg.find(src.type);
    if (!sd || src.id == node) continue;
    for (const auto& o : sd->outputs) {
      const std::string ref = src.id + "." + o.name;
      if (ctx.edit.canConnect(node, input, ref).empty()) out.push_back(ref);
    }
  }
  return out;
}

void Inspector::params(EditorContext& ctx, const NodeSpec& n, const NodeDecl& d) {
  const NodeSpec* atFrame = ctx.shown ? ctx.shown->find(n.id) : nullptr;
  for (const auto& p : d.params) {
    const std::string name = n.id + "." + p.name;
    KeyState key;
    if (keyable(p)) {
      GraphEditor::Target t;
      t.node = n.id;
      t.param = p.name;
      key = keyState(ctx, t, name);
    }
    // A keyed value shows what the current frame sets.
    const auto& values = key.animated && atFrame ? atFrame->params : n.params;
    const ParamEdit e = paramWidget(p, shownValue(p, values), isWritten(p, n.params), name);
    if (keyable(p)) {
      ImGui::SameLine();
      if (keyButton(key, "key:" + name)) toggleKey(ctx, key, p.name, toYaml(shownValue(p, values)));
    }
    if (e.kind == ParamEdit::Set && key.animated)
      setKeyedValue(ctx, key, p.name, e.yaml);
    else if (e.kind == ParamEdit::Set)
      ctx.ok(ctx.edit.setParam(n.id, p.name, e.yaml));
    else if (e.kind == ParamEdit::Reset)
      ctx.ok(ctx.edit.resetParam(n.id, p.name));
    else if (e.kind == ParamEdit::Browse) {
      browseNode_ = n.id;
      browseParam_ = p.name;
      const Value v = shownValue(p, n.params);
      std::string start = std::holds_alternative<std::string>(v) ? std::get<std::string>(v) : "";
      if (!start.empty() && start[0] != '/') start = ctx.edit.graph().directory() + "/" + start;
      browser_.open(p.folders ? "Choose a file or folder" : "Choose a file",
                    start.empty() ? ctx.edit.graph().directory() : start, {}, false, p.folders);
    }
    if (e.released) ctx.edit.sealStep();
  }
}

void Inspector::layerStack(EditorContext& ctx, const NodeSpec& n, const InputDecl& in) {
  const InputSpec* spec = n.input(in.name);
  const int count = spec ? int(spec->links.size()) : 0;
  ImGui::TextUnformatted(in.name.c_str());
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", in.doc.c_str());
  for (int i = 0; i < count; ++i) {
    const Connection& c = spec->links[i];
    const std::string base = n.id + "." + in.name + "." + std::to_string(i);
    ImGui::PushID(base.c_str());
    ImGui::Separator();
    ImGui::Text("%d  %s", i, linkText(c).c_str());
    ImGui::SameLine(ImGui::GetContentRegionAvail().x - 70);
    ImGui::BeginDisabled(i == 0);
    if (ImGui::ArrowButton("up", ImGuiDir_Up)) ctx.ok(ctx.edit.moveLink(n.id, in.name, i, i - 1));
    ImGui::EndDisabled();
    marks().markLastItem(base + ".up");
    ImGui::SameLine();
    ImGui::BeginDisabled(i == count - 1);
    if (ImGui::ArrowButton("down", ImGuiDir_Down))
      ctx.ok(ctx.edit.moveLink(n.id, in.name, i, i + 1));
    ImGui::EndDisabled();
    marks().markLastItem(base + ".down");
    ImGui::SameLine();
    bool removed = false;
    if (ImGui::SmallButton("x")) removed = ctx.ok(ctx.edit.disconnect(n.id, in.name, i));
    marks().markLastItem(base + ".remove");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("remove this layer");
    const NodeSpec* atFrame = ctx.shown ? ctx.shown->find(n.id) : nullptr;
    const InputSpec* inAtFrame = atFrame ? atFrame->input(in.name) : nullptr;
    if (!removed)
      for (const auto& lp : in.linkParams) {
        KeyState key;
        if (keyable(lp)) {
          GraphEditor::Target t;
          t.node = n.id;
          t.input = in.name;
          t.link = i;
          t.attr = lp.name;
          key = keyState(ctx, t, linkTrackName(n, *spec, i, lp.name));
        }
        const auto& attrs = key.animated && inAtFrame && int(inAtFrame->links.size()) > i
                                ? inAtFrame->links[i].attrs
                                : c.attrs;
        const ParamEdit e =
            paramWidget(lp, shownValue(lp, attrs), isWritten(lp, c.attrs), base + "." + lp.name);
        if (keyable(lp)) {
          ImGui::SameLine();
          if (keyButton(key, "key:" + base + "." + lp.name))
            toggleKey(ctx, key, lp.name, toYaml(shownValue(lp, attrs)));
        }
        if (e.kind == ParamEdit::Set && key.animated)
          setKeyedValue(ctx, key, lp.name, e.yaml);
        else if (e.kind == ParamEdit::Set)
          ctx.ok(ctx.edit.setLinkAttr(n.id, in.name, i, lp.name, e.yaml));
        else if (e.kind == ParamEdit::Reset)
          ctx.ok(ctx.edit.resetLinkAttr(n.id, in.name, i, lp.name));
        if (e.released) ctx.edit.sealStep();
      }
    ImGui::PopID();
    if (removed) break;  // indices moved: draw the rest next frame
  }
  ImGui::Separator();
  const auto options = candidates(ctx, n.id, in.name);
  ImGui::SetNextItemWidth(-1);
  const std::string addMark = n.id + "." + in.name + ".add";
  if (ImGui::BeginCombo(("##" + addMark).c_str(), "add a layer...")) {
    for (const auto& o : options) {
      const bool chosen = ImGui::Selectable(o.c_str());
      marks().markLastItem("menu:layer." + o);
      if (chosen && ctx.ok(ctx.edit.connect(n.id, in.name, o)))
        ctx.log.info("layer " + o + " added to " + n.id);
    }
    ImGui::EndCombo();
  }
  marks().markLastItem(addMark);
}

void Inspector::inputs(EditorContext& ctx, const NodeSpec& n, const NodeDecl& d) {
  for (const auto& in : d.inputs) {
    if (in.multi) {
      layerStack(ctx, n, in);
      continue;
    }
    const InputSpec* spec = n.input(in.name);
    const std::string now = spec && !spec->links.empty() ? linkText(spec->links.front()) : "";
    const std::string mark = n.id + ".input." + in.name;
    ImGui::PushID(mark.c_str());
    if (ImGui::BeginCombo(in.name.c_str(), now.empty() ? "(not connected)" : now.c_str())) {
      if (!now.empty() && ImGui::Selectable("(disconnect)"))
        ctx.ok(ctx.edit.disconnect(n.id, in.name));
      for (const auto& o : candidates(ctx, n.id, in.name)) {
        const bool chosen = ImGui::Selectable(o.c_str(), o == now);
        marks().markLastItem("menu:input." + o);
        if (chosen) ctx.ok(ctx.edit.connect(n.id, in.name, o));
      }
      ImGui::EndCombo();
    }
    marks().markLastItem(mark);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s%s", in.doc.c_str(), in.required ? "" : " (optional)");
    ImGui::PopID();
  }
}

void Inspector::draw(EditorContext& ctx) {
  std::string chosen;
  if (browser_.draw(chosen))
    ctx.ok(ctx.edit.setParam(browseNode_, browseParam_, "\"" + chosen + "\""));

  // Commands replace the graph, so widgets read a copy of the node, never the live one.
  const NodeSpec* live = ctx.focus.empty() ? nullptr : ctx.edit.graph().find(ctx.focus);
  if (!live) {
    const Graph& g = ctx.edit.graph();
    ImGui::Text("graph '%s'", g.name.c_str());
    ImGui::TextDisabled("%s", g.file.empty() ? "not saved yet" : g.file.c_str());
    ImGui::TextWrapped(
        "Select a node to edit it. Right-click the canvas to add a node; drag from an output "
        "pin to an input pin to link; Delete removes the selection.");
    return;
  }
  NodeSpec copy = *live;
  const NodeSpec* n = &copy;
  const NodeDecl* d = ctx.reg.find(n->type);
  if (renameFor_ != n->id) {
    renameFor_ = n->id;
    renameBuffer_ = n->id;
  }
  ImGui::SetNextItemWidth(160);
  if (ImGui::InputText("##id", &renameBuffer_, ImGuiInputTextFlags_EnterReturnsTrue) &&
      renameBuffer_ != n->id) {
    const std::string old = n->id;
    if (ctx.ok(ctx.edit.renameNode(old, renameBuffer_))) {
      ctx.select(renameBuffer_);
      renameFor_ = renameBuffer_;
      return;
    }
    renameBuffer_ = old;
  }
  marks().markLastItem("inspector.id");
  ImGui::SameLine();
  ImGui::TextDisabled("%s", n->type.c_str());
  if (!d) {
    ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "unknown node type");
    return;
  }
  ImGui::TextWrapped("%s", d->doc.c_str());
  if (const NodeStatus* st = ctx.live.status(n->id); st && !st->error.empty())
    ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", st->error.c_str());
  ImGui::PushItemWidth(ImGui::GetContentRegionAvail().x * 0.6f);
  if (!d->params.empty() && ImGui::CollapsingHeader("Parameters", ImGuiTreeNodeFlags_DefaultOpen))
    params(ctx, *n, *d);
  // A command above may have changed the node: take a fresh copy.
  if (!(live = ctx.edit.graph().find(ctx.focus))) return ImGui::PopItemWidth();
  copy = *live;
  if (!d->inputs.empty() && ImGui::CollapsingHeader("Inputs", ImGuiTreeNodeFlags_DefaultOpen))
    inputs(ctx, *n, *d);
  if (!(live = ctx.edit.graph().find(ctx.focus))) return ImGui::PopItemWidth();
  copy = *live;
  if (!d->outputs.empty() && ImGui::CollapsingHeader("Outputs", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (const auto& o : d->outputs) {
      const bool viewed = ctx.viewNode == n->id && (ctx.viewPort == o.name ||
                                                    (ctx.viewPort.empty() && &o == &d->outputs[0]));
      if (ImGui::RadioButton((o.name + " (" + toString(o.type) + ")").c_str(), viewed)) {
        ctx.viewNode = n->id;
        ctx.viewPort = o.name;
      }
      marks().markLastItem("view:" + n->id + "." + o.name);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", o.doc.c_str());
    }
  }
  ImGui::PopItemWidth();
}

}  // namespace strata::editor
