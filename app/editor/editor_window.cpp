#include "editor/editor_window.h"

#include <epoxy/gl.h>
// GLFW after the GL loader, and without its own GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace strata::editor {

namespace {

std::string glfwError() {
  const char* what = nullptr;
  glfwGetError(&what);
  return what ? what : "unknown GLFW error";
}

}  // namespace

std::unique_ptr<EditorWindow> EditorWindow::open(int width, int height, std::string& error) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    error =
        "no display to open a window on (DISPLAY is not set); run it in a desktop session, "
        "or headless as: xvfb-run -a -s '-screen 0 1600x1000x24' strata edit ...";
    return nullptr;
  }
  if (!glfwInit()) {
    error = "cannot start GLFW: " + glfwError();
    return nullptr;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  auto w = std::unique_ptr<EditorWindow>(new EditorWindow());
  w->window_ = glfwCreateWindow(width, height, "strata edit", nullptr, nullptr);
  if (!w->window_) {
    error = "cannot open a window with OpenGL 4.5 core: " + glfwError();
    glfwTerminate();
    return nullptr;
  }
  glfwMakeContextCurrent(w->window_);
  glfwSwapInterval(1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing to litter the working folder with
  // DejaVu (Debian's fonts-dejavu-core) carries the symbols node docs use (−, ·, σ, ³, →);
  // ImGui's built-in font is ASCII only and stays the fallback.
  static const ImWchar ranges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2000, 0x206F, 0x2070,
                                   0x209F, 0x2190, 0x21FF, 0x2200, 0x22FF, 0x25A0,
                                   0x25FF, 0};
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (std::FILE* f = std::fopen(font, "rb")) {
    std::fclose(f);
    io.Fonts->AddFontFromFileTTF(font, 15.0f, nullptr, ranges);
  }
  ImGui::StyleColorsDark();
  ImGui::GetStyle().FrameRounding = 3;
  ImGui_ImplGlfw_InitForOpenGL(w->window_, true);
  ImGui_ImplOpenGL3_Init("#version 450 core");
  return w;
}

EditorWindow::~EditorWindow() {
  if (!window_) return;
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

gl::ContextInfo EditorWindow::info() const {
  gl::ContextInfo i;
  i.platform = "window";
  i.renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  i.version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &i.max3DTextureSize);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &i.max2DTextureSize);
  return i;
}

void EditorWindow::beginFrame(bool wait) {
  if (wait)
    glfwWaitEventsTimeout(0.25);
  else
    glfwPollEvents();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
}

void EditorWindow::render() {
  ImGui::Render();
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, w, h);
  glClearColor(0.08f, 0.08f, 0.09f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

io::Image EditorWindow::capture(const MarkedRect* crop) const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  int x0 = 0, y0 = 0, x1 = w, y1 = h;
  if (crop) {
    x0 = std::clamp(int(crop->min.x), 0, w);
    y0 = std::clamp(int(crop->min.y), 0, h);
    x1 = std::clamp(int(crop->max.x), x0, w);
    y1 = std::clamp(int(crop->max.y), y0, h);
  }
  std::vector<unsigned char> rgba(size_t(w) * h * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  io::Image img;
  img.width = x1 - x0;
  img.height = y1 - y0;
  img.channels = {"R", "G", "B"};
  img.pixels.resize(size_t(img.width) * img.height * 3);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c)  // GL rows run bottom-up
        img.pixels[(size_t(y) * img.width + x) * 3 + c] =
            rgba[(size_t(h - 1 - (y0 + y)) * w + (x0 + x)) * 4 + c] / 255.0f;
  return img;
}

void EditorWindow::present() {
  glfwSwapBuffers(window_);
}

bool EditorWindow::closeRequested() const {
  return glfwWindowShouldClose(window_);
}

void EditorWindow::cancelClose() {
  glfwSetWindowShouldClose(window_, GLFW_FALSE);
}

void EditorWindow::setTitle(const std::string& title) {
  glfwSetWindowTitle(window_, title.c_str());
}

}  // namespace strata::editor
