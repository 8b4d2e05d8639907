#include "editor/param_widgets.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <cmath>
#include <cstdio>

#include "editor/ui_marks.h"

namespace strata::editor {

std::string yamlNumber(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", x);
  return buf;
}

namespace {

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + yamlNumber(v[i]);
  return s + "]";
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

double asNumber(const Value& v, double fallback) {
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto i = std::get_if<int64_t>(&v)) return double(*i);
  if (auto l = std::get_if<std::vector<double>>(&v); l && !l->empty()) return (*l)[0];
  return fallback;
}

std::vector<double> asList(const Value& v) {
  if (auto l = std::get_if<std::vector<double>>(&v)) return *l;
  if (auto d = std::get_if<double>(&v)) return {*d};
  if (auto i = std::get_if<int64_t>(&v)) return {double(*i)};
  return {};
}

// The slider's span: the declared UI range, else the valid range when it is finite and
// reasonably narrow. Returns false when a drag (no end stops) suits better.
bool sliderSpan(const ParamDecl& d, double& lo, double& hi) {
  lo = std::isnan(d.uiMin) ? d.min : d.uiMin;
  hi = std::isnan(d.uiMax) ? d.max : d.uiMax;
  return std::isfinite(lo) && std::isfinite(hi) && hi > lo && hi - lo <= 1e4;
}

void tooltip(const ParamDecl& d) {
  if (!ImGui::IsItemHovered()) return;
  std::string t = d.doc;
  if (std::isfinite(d.min) || std::isfinite(d.max))
    t += "\nvalid: " + yamlNumber(d.min) + " .. " + yamlNumber(d.max);
  if (!std::holds_alternative<std::monostate>(d.def)) t += "\ndefault: " + toYaml(d.def);
  if (!d.choices.empty()) {
    t += "\none of:";
    for (const auto& c : d.choices) t += " " + c;
  }
  ImGui::SetTooltip("%s", t.c_str());
}

// A float with the slider or drag the declaration suits. True when it moved.
bool numberWidget(const char* label, const ParamDecl& d, float& x) {
  double lo, hi;
  if (sliderSpan(d, lo, hi)) {
    const bool log = lo > 0 && hi / lo >= 1e3;  // decades apart: equal steps per decade
    return ImGui::SliderFloat(label, &x, float(lo), float(hi), "%.4g",
                              log ? ImGuiSliderFlags_Logarithmic : 0);
  }
  const float speed = std::max(0.001f, std::fabs(x) * 0.01f);
  const float mn = std::isfinite(d.min) ? float(d.min) : -FLT_MAX;
  const float mx = std::isfinite(d.max) ? float(d.max) : FLT_MAX;
  return ImGui::DragFloat(label, &x, speed, mn, mx, "%.4g");
}

}  // namespace

std::string toYaml(const Value& v) {
  struct Visitor {
    std::string operator()(std::monostate) const { return "null"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return yamlNumber(d); }
    std::string operator()(const std::string& s) const { return quoted(s); }
    std::string operator()(const std::vector<double>& l) const { return list(l); }
    std::string operator()(const std::vector<Tuple>& t) const {
      std::string s = "[";
      for (size_t i = 0; i < t.size(); ++i) s += (i ? ", " : "") + list(t[i]);
      return s + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

ParamEdit paramWidget(const ParamDecl& d, const Value& current, bool isWritten,
                      const std::string& mark) {
  ParamEdit edit;
  bool ownMarks = false;  // the widget marked itself and gave its own tooltip
  ImGui::PushID(mark.c_str());
  const char* label = d.name.c_str();
  switch (d.type) {
    case ParamType::Bool: {
      bool b = std::holds_alternative<bool>(current) && std::get<bool>(current);
      if (ImGui::Checkbox(label, &b)) edit = {ParamEdit::Set, b ? "true" : "false", true};
      break;
    }
    case ParamType::Int: {
      int i = int(asNumber(current, 0));
      double lo, hi;
      const bool moved = sliderSpan(d, lo, hi)
                             ? ImGui::SliderInt(label, &i, int(lo), int(hi))
                             : ImGui::DragInt(label, &i, std::max(1.0f, std::abs(i) * 0.01f),
                                              std::isfinite(d.min) ? int(d.min) : INT_MIN,
                                              std::isfinite(d.max) ? int(d.max) : INT_MAX);
      if (moved) edit = {ParamEdit::Set, std::to_string(i)};
      break;
    }
    case ParamType::Float: {
      float x = float(asNumber(current, 0));
      if (numberWidget(label, d, x)) edit = {ParamEdit::Set, yamlNumber(x)};
      break;
    }
    case ParamType::Enum: {
      const std::string now = std::holds_alternative<std::string>(current)
                                  ? std::get<std::string>(current)
                                  : std::string();
      if (ImGui::BeginCombo(label, now.c_str())) {
        for (const auto& c : d.choices)
          if (ImGui::Selectable(c.c_str(), c == now)) edit = {ParamEdit::Set, quoted(c), true};
        ImGui::EndCombo();
      }
      break;
    }
    case ParamType::String:
    case ParamType::Path: {
      std::string s = std::holds_alternative<std::string>(current) ? std::get<std::string>(current)
                                                                   : std::string();
      if (d.type == ParamType::Path)
        ImGui::SetNextItemWidth(ImGui::CalcItemWidth() - ImGui::GetFrameHeight() -
                                ImGui::GetStyle().ItemInnerSpacing.x);
      ImGui::InputText(d.type == ParamType::Path ? "##path" : label, &s);
      if (ImGui::IsItemDeactivatedAfterEdit()) edit = {ParamEdit::Set, quoted(s), true};
      tooltip(d);
      marks().markLastItem(mark);
      if (d.type == ParamType::Path) {
        ImGui::SameLine(0, ImGui::GetStyle().ItemInnerSpacing.x);
        if (ImGui::Button("...", ImVec2(ImGui::GetFrameHeight(), 0))) edit.kind = ParamEdit::Browse;
        marks().markLastItem(mark + ".browse");
        ImGui::SameLine(0, ImGui::GetStyle().ItemInnerSpacing.x);
        ImGui::TextUnformatted(label);
      }
      ownMarks = true;
      break;
    }
    case ParamType::Vec3: {
      auto v = asList(current);
      v.resize(3, 0.0);
      float f[3] = {float(v[0]), float(v[1]), float(v[2])};
      if (ImGui::DragFloat3(label, f, 0.01f)) edit = {ParamEdit::Set, list({f[0], f[1], f[2]})};
      break;
    }
    case ParamType::Color: {
      const auto v = asList(current);
      if (v.size() == 3) {
        float f[3] = {float(v[0]), float(v[1]), float(v[2])};
        const ImGuiColorEditFlags flags =
            ImGuiColorEditFlags_Float | (d.max > 1 ? ImGuiColorEditFlags_HDR : 0);
        if (ImGui::ColorEdit3(label, f, flags)) edit = {ParamEdit::Set, list({f[0], f[1], f[2]})};
      } else {
        // A grey value stays one number (as written); "rgb" turns it into a colour.
        float x = float(v.empty() ? 1.0 : v[0]);
        ImGui::SetNextItemWidth(ImGui::CalcItemWidth() - ImGui::GetFrameHeight() * 1.6f);
        if (numberWidget(("##" + d.name).c_str(), d, x)) edit = {ParamEdit::Set, yamlNumber(x)};
        tooltip(d);
        marks().markLastItem(mark);
        if (ImGui::IsItemDeactivatedAfterEdit()) edit.released = true;
        ImGui::SameLine(0, ImGui::GetStyle().ItemInnerSpacing.x);
        if (ImGui::SmallButton("rgb")) edit = {ParamEdit::Set, list({x, x, x}), true};
        ImGui::SameLine(0, ImGui::GetStyle().ItemInnerSpacing.x);
        ImGui::TextUnformatted(label);
        ownMarks = true;
      }
      break;
    }
    case ParamType::FloatList: {
      auto v = asList(current);
      bool changed = false;
      for (size_t i = 0; i < v.size(); ++i) {
        ImGui::PushID(int(i));
        float x = float(v[i]);
        ImGui::SetNextItemWidth(std::max(60.0f, ImGui::CalcItemWidth() / float(v.size()) - 4));
        if (numberWidget("##item", d, x)) {
          v[i] = x;
          changed = true;
        }
        marks().markLastItem(mark + "." + std::to_string(i));
        if (ImGui::IsItemDeactivatedAfterEdit()) edit.released = true;
        ImGui::PopID();
        ImGui::SameLine(0, 4);
      }
      if (ImGui::SmallButton("+")) {
        v.push_back(v.empty() ? 0.0 : v.back());
        changed = true;
        edit.released = true;
      }
      if (v.size() > 1) {
        ImGui::SameLine(0, 4);
        if (ImGui::SmallButton("-")) {
          v.pop_back();
          changed = true;
          edit.released = true;
        }
      }
      ImGui::SameLine();
      ImGui::TextUnformatted(label);
      tooltip(d);
      const bool wasScalar =
          std::holds_alternative<double>(current) || std::holds_alternative<int64_t>(current);
      if (changed)
        edit = {ParamEdit::Set, v.size() == 1 && wasScalar ? yamlNumber(v[0]) : list(v),
                edit.released};
      ownMarks = true;
      break;
    }
    case ParamType::TupleList: {
      // Points like [[x, a], ...] are edited as text: the checks say what is wrong.
      std::string s = toYaml(current);
      ImGui::InputText(label, &s);
      if (ImGui::IsItemDeactivatedAfterEdit()) edit = {ParamEdit::Set, s, true};
      break;
    }
  }
  if (!ownMarks) {
    tooltip(d);
    marks().markLastItem(mark);
    if (ImGui::IsItemDeactivatedAfterEdit()) edit.released = true;
  }
  ImGui::PopID();
  if (isWritten) {
    ImGui::SameLine();
    ImGui::PushID((mark + ".reset").c_str());
    if (ImGui::SmallButton("x")) edit = {ParamEdit::Reset, "", true};
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("back to the default");
    ImGui::PopID();
  }
  return edit;
}

}  // namespace strata::editor
