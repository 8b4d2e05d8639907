#include "editor/editor_app.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cstdio>
#include <iostream>

#include "editor/editor_app_impl.h"
#include "editor/ui_marks.h"
#include "graph/graph_animation.h"
#include "graph/param_view.h"

namespace strata::editor {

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

const Graph& EditorApp::shownGraph() {
  ctx_.frame = clampFrame(edit_.graph(), ctx_.frame);
  if (shownFor_ != edit_.revision() || shownFrame_ != ctx_.frame) {
    shownFor_ = edit_.revision();
    shownFrame_ = ctx_.frame;
    ++shownRevision_;
    ctx_.shown = nullptr;
    if (edit_.graph().animation) {
      shown_ = edit_.graph();
      if (const std::string e = applyAnimationFrame(shown_, builtinRegistry(), ctx_.frame);
          !e.empty())
        log_.error("frame " + std::to_string(ctx_.frame) + ": " + e);
      ctx_.shown = &shown_;
    }
  }
  return ctx_.shown ? *ctx_.shown : edit_.graph();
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
    if (pressed(GLFW_KEY_DELETE) && !timeline_.deleteSelectedKey(ctx_))
      canvas_.deleteSelection(ctx_);
    // Blender's: Space plays, the arrows step a frame, Home and End (or Shift+arrow) jump.
    if (pressed(GLFW_KEY_SPACE)) timeline_.togglePlay(ctx_);
    if (pressed(GLFW_KEY_LEFT))
      io.KeyShift ? timeline_.jump(ctx_, false) : timeline_.step(ctx_, -1);
    if (pressed(GLFW_KEY_RIGHT)) io.KeyShift ? timeline_.jump(ctx_, true) : timeline_.step(ctx_, 1);
    if (pressed(GLFW_KEY_HOME)) timeline_.jump(ctx_, false);
    if (pressed(GLFW_KEY_END)) timeline_.jump(ctx_, true);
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

  // Below the canvas: the timeline, then the log.
  const float timelineH = std::floor((h - canvasH) * 0.55f);
  ImGui::SetNextWindowPos(ImVec2(0, top + canvasH));
  ImGui::SetNextWindowSize(ImVec2(left, timelineH));
  if (ImGui::Begin("Timeline", nullptr, fixed)) timeline_.draw(ctx_);
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(0, top + canvasH + timelineH));
  ImGui::SetNextWindowSize(ImVec2(left, h - canvasH - timelineH));
  if (ImGui::Begin("Log", nullptr, fixed)) log_.draw();
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(left, top));
  ImGui::SetNextWindowSize(ImVec2(w - left, viewH));
  if (ImGui::Begin("Viewport", nullptr, fixed | ImGuiWindowFlags_NoScrollbar)) viewport_.draw(ctx_);
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(left, top + viewH));
  ImGui::SetNextWindowSize(ImVec2(w - left, h - viewH));
  if (ImGui::Begin("Inspector", nullptr, fixed)) {
    // The whole panel, for scripts that scroll it ("scroll inspector -5").
    const ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    marks().mark("inspector", at, ImVec2(at.x + size.x, at.y + size.y));
    inspector_.draw(ctx_);
  }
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
    window_->beginFrame(!script_ && idle && settled() && live_.settled() && !timeline_.playing());

    // The passes run before the UI is built, so the viewport draws this frame's texture. While
    // the shot plays, each frame renders once: playback, not refinement.
    timeline_.tick(ctx_, io.DeltaTime);
    live_.setGraph(shownGraph(), shownRevision_, ctx_.viewNode, viewport_.divisor);
    live_.render(idle && !timeline_.playing());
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
