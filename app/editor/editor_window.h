#pragma once
// The editor's window: GLFW with an OpenGL 4.5 core context (the passes run in it too, so the
// viewport draws their textures directly), Dear ImGui's GLFW and OpenGL3 backends, and
// read-back of the finished frame for screenshots.
#include <memory>
#include <string>

#include "editor/ui_marks.h"
#include "gl/context.h"
#include "io/image_io.h"

struct GLFWwindow;

namespace strata::editor {

class EditorWindow {
 public:
  // Null with `error` set when there is no display or no GL 4.5 context.
  static std::unique_ptr<EditorWindow> open(int width, int height, std::string& error);
  ~EditorWindow();
  EditorWindow(const EditorWindow&) = delete;
  EditorWindow& operator=(const EditorWindow&) = delete;

  gl::ContextInfo info() const;
  // Window events, then the backends' new frame. `wait` sleeps until input (or a timeout)
  // when nothing is animating.
  void beginFrame(bool wait);
  void render();                                    // ImGui's draw data into the back buffer
  io::Image capture(const MarkedRect* crop) const;  // the back buffer, after render()
  void present();
  bool closeRequested() const;
  void cancelClose();
  void setTitle(const std::string& title);

 private:
  EditorWindow() = default;
  GLFWwindow* window_ = nullptr;
};

}  // namespace strata::editor
