#pragma once
// ImVec2 arithmetic the canvas's files share (ImGui leaves its operators internal).
#include <imgui.h>

#include <cmath>

namespace strata::editor {

inline ImVec2 operator+(ImVec2 a, ImVec2 b) {
  return {a.x + b.x, a.y + b.y};
}
inline ImVec2 operator-(ImVec2 a, ImVec2 b) {
  return {a.x - b.x, a.y - b.y};
}
inline ImVec2 operator*(ImVec2 a, float s) {
  return {a.x * s, a.y * s};
}
inline float length(ImVec2 a) {
  return std::sqrt(a.x * a.x + a.y * a.y);
}

}  // namespace strata::editor
