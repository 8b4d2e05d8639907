#include "editor/log_panel.h"

#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <ctime>

namespace strata::editor {

void Log::add(LogLevel level, const std::string& text) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[16];
  std::strftime(stamp, sizeof stamp, "%H:%M:%S", std::localtime(&now));
  entries_.push_back({level, stamp, text});
  if (entries_.size() > 2000) entries_.erase(entries_.begin(), entries_.begin() + 500);
  scrollToEnd_ = true;
  if (echo_)
    std::fprintf(stderr, "strata edit: %s%s\n",
                 level == LogLevel::Error     ? "error: "
                 : level == LogLevel::Warning ? "warning: "
                                              : "",
                 text.c_str());
}

void Log::draw() {
  if (ImGui::SmallButton("Clear")) entries_.clear();
  ImGui::Separator();
  ImGui::BeginChild("log-lines");
  for (const auto& e : entries_) {
    const ImVec4 colour = e.level == LogLevel::Error     ? ImVec4(1.0f, 0.45f, 0.4f, 1)
                          : e.level == LogLevel::Warning ? ImVec4(1.0f, 0.8f, 0.4f, 1)
                                                         : ImVec4(0.8f, 0.8f, 0.8f, 1);
    ImGui::TextDisabled("%s", e.time.c_str());
    ImGui::SameLine();
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextWrapped("%s", e.text.c_str());
    ImGui::PopStyleColor();
  }
  if (scrollToEnd_) ImGui::SetScrollHereY(1.0f);
  scrollToEnd_ = false;
  ImGui::EndChild();
}

}  // namespace strata::editor
