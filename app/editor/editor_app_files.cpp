// The editor's file side: opening a graph, saving it, crash recovery of unsaved edits, and the
// questions they ask (unsaved changes, recover?). The frame and the loop: editor_app.cpp.
#include <imgui.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/atomic_file.h"
#include "editor/canvas_layout.h"
#include "editor/editor_app_impl.h"
#include "editor/ui_marks.h"
#include "graph/graph_text_save.h"
#include "graph/graph_yaml.h"

namespace strata::editor {

void EditorApp::open(const std::string& path, bool offerRecovery) {
  const Registry& reg = builtinRegistry();
  Graph g;
  loadErrors_ = false;
  fileText_.clear();
  std::error_code ec;
  if (path.empty()) {
    g.name = "untitled";
  } else if (!std::filesystem::exists(path, ec)) {
    g.name = std::filesystem::path(path).stem().string();
    g.file = path;
    log_.info("new graph: Ctrl+S writes " + path);
  } else {
    Diagnostics d;
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    g = in ? parseGraph(text.str(), path, reg, d) : loadGraphFile(path, reg, d);
    g.file = path;
    if (d.ok()) fileText_ = text.str();  // saving edits this text where the graph changed
    if (!d.ok()) {
      loadErrors_ = true;
      for (const auto& item : d.items()) log_.error(item.format());
      log_.error(path + " has errors; what could be read is open, and saving asks for a new " +
                 "file so the original stays as it was");
    } else {
      log_.info("opened " + path);
    }
  }
  fillMissingPositions(g, reg);
  baseline_ = g;  // the positions laid out here are the editor's, not edits to save
  edit_ = GraphEditor(std::move(g), reg);
  live_.invalidate();
  ctx_.selection.clear();
  ctx_.focus.clear();
  ctx_.viewNode.clear();
  ctx_.viewPort.clear();
  // Start by showing what the first Output shows.
  for (const auto& n : edit_.graph().nodes)
    if (reg.find(n.type) && reg.find(n.type)->category == NodeCategory::Output) {
      ctx_.viewNode = n.id;
      break;
    }
  viewport_.divisor = options_.divisor > 0 ? options_.divisor : autoDivisor();
  canvas_.frameAll();
  recoveryFile_ = recoveryPathFor(edit_.graph().file);
  recoveryRevision_ = -1;
  if (offerRecovery) {
    recovery_ = findRecovery(edit_.graph().file);
    offerRecovery_ = recovery_.has_value();
  }
}

bool EditorApp::save(const std::string& path) {
  Graph g = edit_.graph();
  g.file = path;
  // The user's text, edited where the graph changed: comments, order and style stay.
  const TextSave saved = saveGraphText(g, builtinRegistry(), fileText_, &baseline_);
  try {
    writeTextAtomically(path, saved.text);
  } catch (const std::exception& e) {
    log_.error(std::string("not saved: ") + e.what());
    return false;
  }
  if (!saved.preserved && !fileText_.empty())
    log_.add(LogLevel::Warning, "saved " + path + " in strata's own layout (" + saved.why +
                                    "): its comments and formatting are gone");
  fileText_ = saved.text;
  baseline_ = g;
  const std::string oldRecovery = recoveryFile_;
  edit_.setFile(path);
  edit_.markSaved();
  loadErrors_ = false;
  removeRecovery(oldRecovery);
  recoveryFile_ = recoveryPathFor(path);
  removeRecovery(recoveryFile_);
  log_.info("saved " + path);
  return true;
}

void EditorApp::requestSave() {
  const std::string& file = edit_.graph().file;
  if (file.empty() || loadErrors_) {
    browseFor_ = BrowseFor::SaveAs;
    browser_.open("Save graph as", file.empty() ? "graph.yaml" : file + ".new.yaml", {".yaml"},
                  true);
    return;
  }
  if (save(file) && afterSave_ != Pending::None) {
    perform(afterSave_);
  }
  afterSave_ = Pending::None;
}

void EditorApp::ask(Pending p) {
  if (!edit_.dirty()) return perform(p);
  pending_ = p;
  askUnsaved_ = true;
}

void EditorApp::perform(Pending p) {
  switch (p) {
    case Pending::Quit:
      quit_ = true;
      break;
    case Pending::New:
      removeRecovery(recoveryFile_);
      open("", false);
      break;
    case Pending::Open:
      browseFor_ = BrowseFor::Open;
      browser_.open("Open graph", edit_.graph().directory(), {".yaml", ".yml"});
      break;
    case Pending::None:
      break;
  }
}

void EditorApp::tickRecovery() {
  if (!edit_.dirty()) {
    if (recoveryRevision_ != -1) {
      removeRecovery(recoveryFile_);  // undone back to what is on disk
      recoveryRevision_ = -1;
    }
    return;
  }
  if (edit_.revision() == recoveryRevision_) return;
  const auto now = Clock::now();
  if (std::chrono::duration<double>(now - lastRecovery_).count() < options_.recoverySeconds) return;
  lastRecovery_ = now;
  const std::string err =
      writeRecovery(recoveryFile_, edit_.graph().file, saveGraph(edit_.graph(), builtinRegistry()));
  if (!err.empty())
    log_.error("cannot write the recovery file: " + err);
  else
    recoveryRevision_ = edit_.revision();
}

void EditorApp::drawModals() {
  if (offerRecovery_) {
    ImGui::OpenPopup("Recover unsaved edits");
    offerRecovery_ = false;
  }
  if (ImGui::BeginPopupModal("Recover unsaved edits", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("The last session ended without saving its edits to %s.",
                edit_.graph().file.empty() ? "a new graph" : edit_.graph().file.c_str());
    ImGui::Text("They were kept at %s (%s).", recovery_->path.c_str(), recovery_->written.c_str());
    if (ImGui::Button("Restore them")) {
      Diagnostics d;
      Graph g = parseGraph(recovery_->text, edit_.graph().file, builtinRegistry(), d);
      if (d.ok()) {
        fillMissingPositions(g, builtinRegistry());
        g.file = edit_.graph().file;
        ctx_.ok(edit_.replaceGraph(std::move(g)));
        log_.info("restored unsaved edits from " + recovery_->path + " (Ctrl+Z undoes)");
      } else {
        for (const auto& item : d.items()) log_.error("recovery file: " + item.format());
      }
      ImGui::CloseCurrentPopup();
    }
    marks().markLastItem("button:recovery.restore");
    ImGui::SameLine();
    if (ImGui::Button("Discard them")) {
      removeRecovery(recovery_->path);
      log_.info("discarded the recovery file");
      ImGui::CloseCurrentPopup();
    }
    marks().markLastItem("button:recovery.discard");
    ImGui::EndPopup();
  }

  if (askUnsaved_) {
    ImGui::OpenPopup("Unsaved changes");
    askUnsaved_ = false;
  }
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s has unsaved changes.",
                edit_.graph().file.empty() ? "The graph" : edit_.graph().file.c_str());
    if (ImGui::Button("Save")) {
      ImGui::CloseCurrentPopup();
      afterSave_ = pending_;
      requestSave();
    }
    marks().markLastItem("button:unsaved.save");
    ImGui::SameLine();
    if (ImGui::Button("Discard")) {
      ImGui::CloseCurrentPopup();
      removeRecovery(recoveryFile_);
      edit_.markSaved();  // what is discarded is not "unsaved" any more
      perform(pending_);
    }
    marks().markLastItem("button:unsaved.discard");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    marks().markLastItem("button:unsaved.cancel");
    ImGui::EndPopup();
  }

  std::string chosen;
  if (browser_.draw(chosen)) {
    if (browseFor_ == BrowseFor::Open) {
      open(chosen, true);
    } else if (browseFor_ == BrowseFor::SaveAs) {
      if (save(chosen) && afterSave_ != Pending::None) perform(afterSave_);
      afterSave_ = Pending::None;
    }
    browseFor_ = BrowseFor::None;
  }
}

}  // namespace strata::editor
