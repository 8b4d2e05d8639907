#pragma once
// A headless OpenGL 4.5 core context through EGL: the EGL device platform on GPU machines,
// Mesa's surfaceless platform otherwise. No window, no display server.
#include <cstdint>
#include <memory>
#include <string>

namespace strata::gl {

struct ContextInfo {
  std::string platform;  // "device", "surfaceless" or "default"
  std::string renderer;
  std::string version;
  int max3DTextureSize = 0;
  int max2DTextureSize = 0;
  // Loop passes after which the driver cuts an invocation's loops short (0: none found),
  // measured by gl/loop_probe.h when GpuServices starts.
  int64_t loopLimit = 0;
};

class HeadlessContext {
 public:
  // Throws Error with one line naming what was missing (EGL display, API, GL version).
  // STRATA_EGL_PLATFORM=device|surfaceless forces one platform.
  static std::unique_ptr<HeadlessContext> create(bool debugOutput);
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  const ContextInfo& info() const { return info_; }

 private:
  HeadlessContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
  ContextInfo info_;
};

// Routes GL debug messages (errors and warnings) to stderr. Debug builds turn it on.
void enableDebugOutput();

}  // namespace strata::gl
