#include "editor/editor_app.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "editor/canvas.h"
#include "editor/canvas_layout.h"
#include "editor/editor_window.h"
#include "editor/file_browser.h"
#include "editor/inspector.h"
#include "editor/live_render.h"
#include "editor/recovery.h"
#include "editor/script.h"
#include "editor/ui_marks.h"
#include "editor/viewport.h"
#include "graph/graph_yaml.h"
#include "graph/param_view.h"
#include "nodes.h"

namespace strata::editor {

namespace {

using Clock = std::chrono::steady_clock;

// What a confirmed "unsaved changes" question goes on to do.
enum class Pending { None, Quit, Open, New };

class EditorApp : public ScriptHost {
 public:
  EditorApp(const EditOptions& o, std::unique_ptr<EditorWindow> w)
      : options_(o),
        window_(std::move(w)),
        gpu_(o.shaderDir, window_->info()),
        live_(gpu_, builtinRegistry(), log_),
        viewport_(gpu_),
        edit_(Graph{}, builtinRegistry()),
        ctx_{edit_, builtinRegistry(), live_, log_, {}, {}, {}, {}} {
    live_.maxFrames = o.maxFrames;
  }

  int run();

  // ScriptHost
  bool settled() const override { return live_.revision() == edit_.revision() && live_.upToDate(); }
  std::vector<std::string> lastExecuted() const override { return live_.lastExecuted(); }
  void requestScreenshot(const std::string& path, const MarkedRect* crop) override {
    shotPath_ = path;
    shotCrop_ = crop ? std::optional<MarkedRect>(*crop) : std::nullopt;
  }
  [[noreturn]] void crash() override {
    std::fprintf(stderr, "strata edit: script asked to crash; recovery file left in place\n");
    std::fflush(stderr);
    std::_Exit(3);
  }

 private:
  void open(const std::string& path, bool offerRecovery);
  void newGraph();
  bool save(const std::string& path);
  void requestSave();
  void ask(Pending p);
  void perform(Pending p);
  void drawUi();
  void drawMenu();
  void drawModals();
  void shortcuts();
  void tickRecovery();
  void updateTitle();
  int autoDivisor() const;

  EditOptions options_;
  Log log_;
  std::unique_ptr<EditorWindow> window_;
  GpuServices gpu_;
  LiveRender live_;
  Viewport viewport_;
  GraphEditor edit_;
  EditorContext ctx_;
  Canvas canvas_;
  Inspector inspector_;
  FileBrowser browser_;
  enum class BrowseFor { None, Open, SaveAs } browseFor_ = BrowseFor::None;
  std::optional<ScriptPlayer> script_;
  Pending pending_ = Pending::None, afterSave_ = Pending::None;
  bool askUnsaved_ = false, quit_ = false, loadErrors_ = false;
  std::optional<Recovered> recovery_;
  bool offerRecovery_ = false;
  std::string recoveryFile_;
  int recoveryRevision_ = -1;
  Clock::time_point lastRecovery_ = Clock::now();
  std::string shotPath_;
  std::optional<MarkedRect> shotCrop_;
  std::string openPath_;
  std::string title_;
};

int EditorApp::autoDivisor() const {
  int side = 0;
  for (const auto& n : edit_.graph().nodes)
    if (n.type == "Camera") {
      const ParamView p(builtinRegistry().find("Camera")->params, n.params);
      side = std::max<int>(side, int(std::max(p.integer("width"), p.integer("height"))));
    }
  int d = 1;
  while (side / d > 256 && d < 8) d *= 2;
  return d;
}

void EditorApp::open(const std::string& path, bool offerRecovery) {
  const Registry& reg = builtinRegistry();
  Graph g;
  loadErrors_ = false;
  std::error_code ec;
  if (path.empty()) {
    g.name = "untitled";
  } else if (!std::filesystem::exists(path, ec)) {
    g.name = std::filesystem::path(path).stem().string();
    g.file = path;
    log_.info("new graph: Ctrl+S writes " + path);
  } else {
    Diagnostics d;
    g = loadGraphFile(path, reg, d);
    g.file = path;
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
  try {
    saveGraphFile(g, builtinRegistry(), path);
  } catch (const std::exception& e) {
    log_.error(std::string("not saved: ") + e.what());
    return false;
  }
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

void EditorApp::updateTitle() {
  const Graph& g = edit_.graph();
  const std::string t = "strata edit - " + (g.file.empty() ? std::string("untitled") : g.file) +
                        (edit_.dirty() ? " *" : "");
  if (t != title_) window_->setTitle(title_ = t);
}

void EditorApp::shortcuts() {
  ImGuiIO& io = ImGui::GetIO();
  auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false); };
  if (io.KeyCtrl) {
    if (pressed(GLFW_KEY_S)) {
      if (io.KeyShift) {
        browseFor_ = BrowseFor::SaveAs;
        browser_.open("Save graph as", edit_.graph().file, {".yaml"}, true);
      } else {
        requestSave();
      }
    }
    if (pressed(GLFW_KEY_Q)) ask(Pending::Quit);
    if (pressed(GLFW_KEY_O)) ask(Pending::Open);
    if (pressed(GLFW_KEY_N)) ask(Pending::New);
    // Text fields keep their own undo while they have the keyboard.
    if (!io.WantTextInput) {
      if (pressed(GLFW_KEY_Z) && !io.KeyShift && edit_.undo()) log_.info("undo");
      if (((pressed(GLFW_KEY_Z) && io.KeyShift) || pressed(GLFW_KEY_Y)) && edit_.redo())
        log_.info("redo");
    }
  } else if (!io.WantTextInput && !ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) {
    if (pressed(GLFW_KEY_F)) canvas_.frameAll();
    if (pressed(GLFW_KEY_DELETE)) canvas_.deleteSelection(ctx_);
  }
}

void EditorApp::drawMenu() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("New", "Ctrl+N")) ask(Pending::New);
    if (ImGui::MenuItem("Open...", "Ctrl+O")) ask(Pending::Open);
    if (ImGui::MenuItem("Save", "Ctrl+S")) requestSave();
    marks().markLastItem("menu:file.save");
    if (ImGui::MenuItem("Save As...", "Ctrl+Shift+S")) {
      browseFor_ = BrowseFor::SaveAs;
      browser_.open("Save graph as", edit_.graph().file, {".yaml"}, true);
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) ask(Pending::Quit);
    ImGui::EndMenu();
  }
  marks().markLastItem("menu:file");
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, edit_.canUndo())) edit_.undo();
    if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, edit_.canRedo())) edit_.redo();
    if (ImGui::MenuItem("Delete selection", "Del")) canvas_.deleteSelection(ctx_);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Frame all nodes", "F")) canvas_.frameAll();
    ImGui::EndMenu();
  }
  ImGui::TextDisabled("   %s%s",
                      edit_.graph().file.empty() ? "untitled" : edit_.graph().file.c_str(),
                      edit_.dirty() ? "  (unsaved)" : "");
  ImGui::EndMainMenuBar();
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

void EditorApp::drawUi() {
  // Selections may name nodes an undo removed.
  std::erase_if(ctx_.selection, [&](const std::string& id) { return !edit_.graph().find(id); });
  if (!ctx_.focus.empty() && !edit_.graph().find(ctx_.focus)) ctx_.focus.clear();

  drawMenu();
  const ImGuiIO& io = ImGui::GetIO();
  const float top = ImGui::GetFrameHeight();
  const float w = io.DisplaySize.x, h = io.DisplaySize.y - top;
  const float left = std::floor(w * 0.58f), canvasH = std::floor(h * 0.72f);
  const float viewH = std::floor(h * 0.52f);
  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;

  ImGui::SetNextWindowPos(ImVec2(0, top));
  ImGui::SetNextWindowSize(ImVec2(left, canvasH));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  if (ImGui::Begin("Graph", nullptr,
                   fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse))
    canvas_.draw(ctx_);
  ImGui::End();
  ImGui::PopStyleVar();

  ImGui::SetNextWindowPos(ImVec2(0, top + canvasH));
  ImGui::SetNextWindowSize(ImVec2(left, h - canvasH));
  if (ImGui::Begin("Log", nullptr, fixed)) log_.draw();
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(left, top));
  ImGui::SetNextWindowSize(ImVec2(w - left, viewH));
  if (ImGui::Begin("Viewport", nullptr, fixed | ImGuiWindowFlags_NoScrollbar)) viewport_.draw(ctx_);
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(left, top + viewH));
  ImGui::SetNextWindowSize(ImVec2(w - left, h - viewH));
  if (ImGui::Begin("Inspector", nullptr, fixed)) inspector_.draw(ctx_);
  ImGui::End();

  drawModals();
  shortcuts();
}

int EditorApp::run() {
  open(options_.graph, true);
  if (!options_.script.empty()) {
    try {
      script_ = ScriptPlayer::load(options_.script);
    } catch (const std::exception& e) {
      std::cerr << "strata edit: " << e.what() << "\n";
      return 1;
    }
    log_.setEcho(true);
  }
  int status = 0;
  while (!quit_) {
    ImGuiIO& io = ImGui::GetIO();
    bool mouseHeld = false;
    for (bool b : io.MouseDown) mouseHeld = mouseHeld || b;
    const bool idle = !mouseHeld;
    window_->beginFrame(!script_ && idle && settled() && live_.settled());

    // The passes run before the UI is built, so the viewport draws this frame's texture.
    live_.setGraph(edit_.graph(), edit_.revision(), ctx_.viewNode, viewport_.divisor);
    live_.render(idle);
    viewport_.refresh(ctx_);

    if (script_) script_->feed(io, marks(), *this);
    ImGui::NewFrame();
    marks().beginFrame();
    drawUi();
    marks().endFrame();
    window_->render();
    if (!shotPath_.empty()) {
      try {
        io::writeImage(shotPath_, window_->capture(shotCrop_ ? &*shotCrop_ : nullptr));
        log_.info("screenshot " + shotPath_);
      } catch (const std::exception& e) {
        log_.error(std::string("screenshot: ") + e.what());
        status = 1;
      }
      shotPath_.clear();
    }
    window_->present();
    tickRecovery();
    updateTitle();
    if (window_->closeRequested()) {
      window_->cancelClose();
      ask(Pending::Quit);
    }
    if (script_ && script_->failed()) {
      std::cerr << "strata edit: " << script_->error() << "\n";
      status = 1;
      break;
    }
    if (script_ && script_->finished()) break;
  }
  // A clean exit leaves no recovery file; unsaved edits of a finished script are dropped.
  removeRecovery(recoveryFile_);
  return status;
}

}  // namespace

int runEditor(const EditOptions& options) {
  std::string error;
  auto window = EditorWindow::open(options.windowWidth, options.windowHeight, error);
  if (!window) {
    std::cerr << "strata edit: " << error << "\n";
    return 2;
  }
  int status = 0;
  {
    EditorApp app(options, std::move(window));
    status = app.run();
  }
  return status;
}

}  // namespace strata::editor
