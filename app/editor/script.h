#pragma once
// Script mode (`strata edit --script FILE`): real mouse and keyboard input, fed to ImGui frame
// by frame exactly where the window system's would be, so a test exercises the same code a
// user's hand does. Targets are the names the editor marks on screen each frame
// ("out:hit.hit", "in:ao.hit", "comp.layers.1.gain", "node:ao", "canvas"). The language and
// its parser are in script_parse.h (built without ImGui, so it can be fuzzed alone).
#include <imgui.h>

#include <deque>
#include <string>
#include <vector>

#include "editor/script_parse.h"
#include "editor/ui_marks.h"

namespace strata::editor {

class ScriptHost {
 public:
  virtual ~ScriptHost() = default;
  virtual bool settled() const = 0;
  virtual std::vector<std::string> lastExecuted() const = 0;
  // Captures the window after this frame is drawn; a rectangle crops it.
  virtual void requestScreenshot(const std::string& path, const MarkedRect* crop) = 0;
  [[noreturn]] virtual void crash() = 0;
};

class ScriptPlayer {
 public:
  // Throws Error naming the file and line of an unknown command or a malformed argument.
  static ScriptPlayer load(const std::string& path);
  // Between the platform backend's NewFrame and ImGui::NewFrame.
  void feed(ImGuiIO& io, const UiMarks& marks, ScriptHost& host);
  bool finished() const { return steps_.empty() && micro_.empty() && !failed(); }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  struct Micro {
    enum Kind {
      Glide,
      Down,
      Up,
      KeysDown,
      KeysUp,
      Chars,
      Wait,
      Settle,
      Shot,
      Wheel,
      Expect,
      Crash
    };
    Kind kind = Wait;
    ScriptTarget target;  // Glide, Shot (empty name: the whole window)
    int button = 0;
    int frames = 0;
    std::vector<int> keys;  // GLFW key codes
    std::string text;
    std::vector<std::string> ids;  // Expect
    float amount = 0;
  };
  static Micro micro(Micro::Kind k, int button = 0, int frames = 0);
  void expand(const ScriptStep& s);
  enum class Found { Visible, Missing, Clipped };
  // Where the target is now; Clipped when it is laid out but outside what its window shows.
  Found resolve(const ScriptTarget& target, const UiMarks& marks, ImVec2& at) const;
  std::string clippedMessage(const ScriptTarget& target, const UiMarks& marks, ImVec2 at) const;
  void fail(const std::string& why);

  std::string file_;
  std::deque<ScriptStep> steps_;
  std::deque<Micro> micro_;
  int stepLine_ = 0;
  std::string error_;
  ImVec2 mouse_{10, 10}, glideFrom_{0, 0}, glideTo_{0, 0};
  int glideFrame_ = -1, waitFrames_ = 0, resolveTries_ = 0;
  bool down_[5] = {false, false, false, false, false};
  std::vector<int> held_;
  float wheel_ = 0;
};

}  // namespace strata::editor
