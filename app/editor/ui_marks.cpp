#include "editor/ui_marks.h"

namespace strata::editor {

void UiMarks::beginFrame() {
  current_.clear();
}

void UiMarks::endFrame() {
  previous_ = current_;
}

void UiMarks::mark(const std::string& name, ImVec2 min, ImVec2 max) {
  MarkedRect r{min, max};
  if (ImGui::GetCurrentContext() && ImGui::GetWindowDrawList()) {
    r.clipMin = ImGui::GetWindowDrawList()->GetClipRectMin();
    r.clipMax = ImGui::GetWindowDrawList()->GetClipRectMax();
  }
  current_[name] = r;
}

void UiMarks::markLastItem(const std::string& name) {
  mark(name, ImGui::GetItemRectMin(), ImGui::GetItemRectMax());
}

const MarkedRect* UiMarks::find(const std::string& name) const {
  const auto it = previous_.find(name);
  return it == previous_.end() ? nullptr : &it->second;
}

std::vector<std::string> UiMarks::names() const {
  std::vector<std::string> v;
  for (const auto& [k, r] : previous_) v.push_back(k);
  return v;
}

UiMarks& marks() {
  static UiMarks m;
  return m;
}

}  // namespace strata::editor
