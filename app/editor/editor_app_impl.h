#pragma once
// The editor application's state, shared by its two halves: editor_app.cpp (the frame: layout,
// menu, shortcuts, the loop) and editor_app_files.cpp (the graph's file: open, save, recovery,
// and the questions they ask). Internal to app/editor.
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "editor/canvas.h"
#include "editor/editor_app.h"
#include "editor/editor_context.h"
#include "editor/editor_window.h"
#include "editor/file_browser.h"
#include "editor/inspector.h"
#include "editor/live_render.h"
#include "editor/recovery.h"
#include "editor/script.h"
#include "editor/timeline.h"
#include "editor/viewport.h"
#include "nodes.h"

namespace strata::editor {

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
    live_.maxPasses = o.maxPasses;
  }

  int run();

  // ScriptHost
  bool settled() const override {
    return shownFor_ == edit_.revision() && shownFrame_ == ctx_.frame &&
           live_.revision() == shownRevision_ && live_.upToDate();
  }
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
  // The graph the current frame of the shot sets (ctx_.shown), rebuilt when the graph or the
  // frame changes; what the live render gets.
  const Graph& shownGraph();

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
  Timeline timeline_;
  Graph shown_;
  int shownRevision_ = 0, shownFor_ = -1;
  int64_t shownFrame_ = -1;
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
  std::string fileText_;  // the file as opened (or last saved); empty for a new graph
  Graph baseline_;        // the graph as that text says it, with the editor's own layout
  std::string title_;
};

}  // namespace strata::editor
