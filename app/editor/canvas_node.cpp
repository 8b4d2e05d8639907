// One node on the canvas: its box, title, pins and labels, and the footer that says what it
// costs (GPU time and accumulated passes), or why it does not run.
#include <cstdio>

#include "editor/canvas.h"
#include "editor/canvas_geometry.h"
#include "editor/canvas_layout.h"
#include "editor/port_style.h"
#include "editor/ui_marks.h"

namespace strata::editor {

namespace {

PortType inputColourType(const InputDecl& in) {
  return in.accepts.empty() ? PortType::Color : in.accepts.front();
}

std::string shortMs(double ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ms < 10 ? "%.2f ms" : "%.0f ms", ms);
  return buf;
}

}  // namespace

void Canvas::drawNode(EditorContext& ctx, ImDrawList* dl, const NodeSpec& n, ImVec2 pos) {
  const NodeDecl* d = ctx.reg.find(n.type);
  const NodeBox box = nodeBox(d, pos);
  const ImVec2 a = toScreen(box.pos), b = toScreen(box.pos + box.size);
  const float z = zoom_;
  const bool selected = ctx.selection.count(n.id) > 0;
  const NodeStatus* st = ctx.live.status(n.id);
  const bool failed = st && !st->error.empty();
  const bool waiting = st && !st->waitingOn.empty();

  dl->AddRectFilled(a, b, IM_COL32(40, 40, 46, 240), 6 * z);
  dl->AddRectFilled(a, ImVec2(b.x, a.y + kTitleHeight * z),
                    d ? categoryColor(d->category) : IM_COL32(120, 30, 30, 255), 6 * z,
                    ImDrawFlags_RoundCornersTop);
  const ImU32 border = failed     ? IM_COL32(240, 70, 60, 255)
                       : selected ? IM_COL32(255, 210, 80, 255)
                       : waiting  ? IM_COL32(200, 140, 60, 255)
                                  : IM_COL32(20, 20, 24, 255);
  dl->AddRect(a, b, border, 6 * z, 0, (failed || selected) ? 2.5f : 1.5f);
  marks().mark("node:" + n.id, a, ImVec2(b.x, a.y + kTitleHeight * z));

  ImFont* font = ImGui::GetFont();
  const float fs = ImGui::GetFontSize() * z;
  const std::string title = n.id + (d ? "  " + n.type : "  (unknown type " + n.type + ")");
  dl->PushClipRect(a, b, true);
  dl->AddText(font, fs, a + ImVec2(8 * z, (kTitleHeight * z - fs) * 0.5f),
              IM_COL32(240, 240, 240, 255), title.c_str());
  if (d) {
    for (size_t i = 0; i < d->inputs.size(); ++i) {
      const InputDecl& in = d->inputs[i];
      const ImVec2 p = toScreen(box.inputPin(int(i)));
      const InputSpec* spec = n.input(in.name);
      std::string label = in.name;
      if (in.multi && spec) label += " (" + std::to_string(spec->links.size()) + ")";
      const ImU32 textColour =
          (!spec && in.required) ? IM_COL32(230, 150, 120, 255) : IM_COL32(200, 200, 200, 255);
      dl->AddText(font, fs * 0.92f, p + ImVec2(10 * z, -fs * 0.46f), textColour, label.c_str());
    }
    for (size_t i = 0; i < d->outputs.size(); ++i) {
      const ImVec2 p = toScreen(box.outputPin(int(i)));
      const std::string& label = d->outputs[i].name;
      const float w = font->CalcTextSizeA(fs * 0.92f, FLT_MAX, 0, label.c_str()).x;
      const bool viewed =
          ctx.viewNode == n.id && (ctx.viewPort == label || (ctx.viewPort.empty() && i == 0));
      dl->AddText(font, fs * 0.92f, p + ImVec2(-10 * z - w, -fs * 0.46f),
                  viewed ? IM_COL32(255, 220, 120, 255) : IM_COL32(200, 200, 200, 255),
                  label.c_str());
    }
  }
  // Footer: what the node costs, or why it does not run.
  std::string footer;
  ImU32 footerColour = IM_COL32(160, 200, 160, 255);
  if (failed) {
    footer = "! " + st->error.substr(0, st->error.find('\n'));
    footerColour = IM_COL32(255, 110, 100, 255);
  } else if (waiting) {
    footer = "waits for " + st->waitingOn;
    footerColour = IM_COL32(220, 160, 80, 255);
  } else if (st && st->progress >= 0) {
    footer = std::to_string(int(100 * st->progress)) + "% of a pass";
    if (d && d->stochastic) footer += "  " + std::to_string(ctx.live.frames(n.id)) + " passes";
  } else if (st && st->gpuMs >= 0) {
    footer = shortMs(st->gpuMs);
    if (d && d->stochastic) footer += "  " + std::to_string(ctx.live.frames(n.id)) + " passes";
  } else if (st && !st->scheduled) {
    footer = "not needed";
    footerColour = IM_COL32(140, 140, 140, 255);
  }
  dl->AddText(font, fs * 0.85f, ImVec2(a.x + 8 * z, b.y - kFooterHeight * z + 2 * z), footerColour,
              footer.c_str());
  dl->PopClipRect();

  if (d) {
    for (size_t i = 0; i < d->inputs.size(); ++i) {
      const ImVec2 p = toScreen(box.inputPin(int(i)));
      const ImU32 c = portColor(inputColourType(d->inputs[i]));
      if (n.input(d->inputs[i].name))
        dl->AddCircleFilled(p, kPinRadius * z, c);
      else
        dl->AddCircle(p, kPinRadius * z, c, 0, 2);
      marks().mark("in:" + n.id + "." + d->inputs[i].name, p - ImVec2(3, 3), p + ImVec2(3, 3));
    }
    for (size_t i = 0; i < d->outputs.size(); ++i) {
      const ImVec2 p = toScreen(box.outputPin(int(i)));
      dl->AddCircleFilled(p, kPinRadius * z, portColor(d->outputs[i].type));
      marks().mark("out:" + n.id + "." + d->outputs[i].name, p - ImVec2(3, 3), p + ImVec2(3, 3));
    }
  }
  marks().mark("body:" + n.id, ImVec2(a.x, a.y + kTitleHeight * z), b);
}

}  // namespace strata::editor
