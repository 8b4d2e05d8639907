#include "editor/file_browser.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>

#include "editor/ui_marks.h"

namespace fs = std::filesystem;

namespace strata::editor {

void FileBrowser::open(const std::string& title, const std::string& start,
                       std::vector<std::string> extensions, bool forSaving, bool folders) {
  title_ = title;
  extensions_ = std::move(extensions);
  forSaving_ = forSaving;
  folders_ = folders;
  std::error_code ec;
  fs::path p = start.empty() ? fs::current_path(ec) : fs::absolute(start, ec);
  if (fs::is_directory(p, ec)) {
    folder_ = p.string();
    name_.clear();
  } else {
    folder_ = p.parent_path().string();
    name_ = p.filename().string();
  }
  list(folder_);
  pending_ = true;
}

void FileBrowser::list(const std::string& dir) {
  entries_.clear();
  std::error_code ec;
  for (const auto& e :
       fs::directory_iterator(dir, fs::directory_options::skip_permission_denied, ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || n[0] == '.') continue;
    if (e.is_directory(ec)) {
      entries_.push_back(n + "/");
      continue;
    }
    const bool wanted =
        extensions_.empty() || std::any_of(extensions_.begin(), extensions_.end(), [&](auto& x) {
          return n.size() >= x.size() && n.compare(n.size() - x.size(), x.size(), x) == 0;
        });
    if (wanted) entries_.push_back(n);
  }
  std::sort(entries_.begin(), entries_.end(), [](const std::string& a, const std::string& b) {
    const bool da = a.back() == '/', db = b.back() == '/';
    return da != db ? da : a < b;
  });
}

bool FileBrowser::draw(std::string& chosen) {
  if (pending_) {
    ImGui::OpenPopup(title_.c_str());
    pending_ = false;
  }
  bool done = false;
  ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal(title_.c_str(), nullptr)) {
    ImGui::TextDisabled("%s", folder_.c_str());
    if (ImGui::Button("Up")) {
      folder_ = fs::path(folder_).parent_path().string();
      list(folder_);
    }
    ImGui::BeginChild("entries", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 2), true);
    for (const auto& e : entries_) {
      const bool picked =
          ImGui::Selectable(e.c_str(), e == name_, ImGuiSelectableFlags_AllowDoubleClick);
      marks().markLastItem("browser.entry." + e);
      if (picked) {
        if (e.back() == '/') {
          folder_ = (fs::path(folder_) / e.substr(0, e.size() - 1)).string();
          list(folder_);
          break;
        }
        name_ = e;
        if (ImGui::IsMouseDoubleClicked(0)) {
          chosen = (fs::path(folder_) / name_).string();
          done = true;
        }
      }
    }
    ImGui::EndChild();
    ImGui::SetNextItemWidth(-1);
    ImGui::InputText("##name", &name_);
    if (ImGui::Button(forSaving_ ? "Save" : "Open") && !name_.empty()) {
      chosen = fs::path(name_).is_absolute() ? name_ : (fs::path(folder_) / name_).string();
      done = true;
    }
    marks().markLastItem("button:browser.open");
    if (folders_) {
      ImGui::SameLine();
      if (ImGui::Button("Use this folder")) {
        chosen = folder_;
        done = true;
      }
      marks().markLastItem("button:browser.folder");
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    if (done) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  return done;
}

}  // namespace strata::editor
