#include "gl/context.h"

#include <dlfcn.h>
#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <link.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "base/error.h"

namespace strata::gl {

namespace {

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

struct Candidate {
  std::string platform;
  EGLDisplay display;
};

std::vector<Candidate> candidateDisplays(std::string& tried) {
  std::vector<Candidate> out;
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const char* forced = std::getenv("STRATA_EGL_PLATFORM");
  const std::string want = forced ? forced : "";
  if ((want.empty() || want == "device") && hasExtension(clientExt, "EGL_EXT_device_enumeration") &&
      hasExtension(clientExt, "EGL_EXT_platform_device")) {
    EGLint count = 0;
    eglQueryDevicesEXT(0, nullptr, &count);
    std::vector<EGLDeviceEXT> devices(count);
    if (count > 0) eglQueryDevicesEXT(count, devices.data(), &count);
    for (EGLint i = 0; i < count; ++i) {
      // Mesa lists its software device too; prefer real hardware, leave software to surfaceless.
      const char* devExt = eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS);
      if (want.empty() && hasExtension(devExt, "EGL_MESA_device_software")) continue;
      EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (d != EGL_NO_DISPLAY) out.push_back({"device", d});
    }
    tried += "device";
  }
  if ((want.empty() || want == "surfaceless") &&
      hasExtension(clientExt, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) out.push_back({"surfaceless", d});
    tried += tried.empty() ? "surfaceless" : ", surfaceless";
  }
  if (want.empty()) {
    EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (d != EGL_NO_DISPLAY) out.push_back({"default", d});
    tried += tried.empty() ? "default" : ", default";
  }
  return out;
}

void GLAPIENTRY debugCallback(GLenum, GLenum type, GLuint, GLenum severity, GLsizei,
                              const GLchar* message, const void*) {
  if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
  std::fprintf(stderr, "strata: GL %s: %s\n", type == GL_DEBUG_TYPE_ERROR ? "error" : "warning",
               message);
}

// Mesa keeps a few process-wide caches in its driver module, filled the first time a shader
// uses some features (our chunked compute passes reach one) and never frees them. eglTerminate
// unloads the module, and LeakSanitizer, scanning at exit, then finds those blocks referenced by
// nothing mapped: 128 bytes "leaked" per process from an unknown module. Keeping the driver
// mapped until the process ends, as it would be in any process that rendered, leaves them
// reachable; it costs nothing and hides nothing of ours.
int keepDriverLoaded(dl_phdr_info* info, size_t, void*) {
  const char* name = info->dlpi_name;
  if (name && (std::strstr(name, "_dri.so") || std::strstr(name, "libgallium")))
    dlopen(name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
  return 0;
}

}  // namespace

std::unique_ptr<HeadlessContext> HeadlessContext::create(bool debugOutput) {
  std::string tried;
  std::vector<Candidate> displays;
  try {
    displays = candidateDisplays(tried);
  } catch (...) {
  }
  if (displays.empty())
    throw Error("no usable EGL display (tried: " + (tried.empty() ? "none" : tried) +
                "); install libegl1 and a driver (Mesa: libegl-mesa0 libgl1-mesa-dri)");
  std::string why;
  for (const auto& c : displays) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(c.display, &major, &minor)) {
      why += c.platform + ": eglInitialize failed; ";
      continue;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      why += c.platform + ": no desktop OpenGL API; ";
      eglTerminate(c.display);
      continue;
    }
    const EGLint attrs[] = {EGL_CONTEXT_MAJOR_VERSION,
                            4,
                            EGL_CONTEXT_MINOR_VERSION,
                            5,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_CONTEXT_OPENGL_DEBUG,
                            debugOutput ? EGL_TRUE : EGL_FALSE,
                            EGL_NONE};
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(eglQueryString(c.display, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
      const EGLint cfgAttrs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                 EGL_PBUFFER_BIT, EGL_NONE};
      EGLint n = 0;
      eglChooseConfig(c.display, cfgAttrs, &config, 1, &n);
      if (n == 0) config = EGL_NO_CONFIG_KHR;
    }
    EGLContext ctx = eglCreateContext(c.display, config, EGL_NO_CONTEXT, attrs);
    if (ctx == EGL_NO_CONTEXT) {
      why += c.platform + ": no OpenGL 4.5 core context; ";
      eglTerminate(c.display);
      continue;
    }
    if (!eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
      why += c.platform + ": cannot make a surfaceless context current; ";
      eglDestroyContext(c.display, ctx);
      eglTerminate(c.display);
      continue;
    }
    std::unique_ptr<HeadlessContext> out(new HeadlessContext());
    out->display_ = c.display;
    out->context_ = ctx;
    out->info_.platform = c.platform;
    out->info_.renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    out->info_.version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &out->info_.max3DTextureSize);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &out->info_.max2DTextureSize);
    if (epoxy_gl_version() < 45) {
      why += c.platform + ": GL " + out->info_.version + " is older than 4.5; ";
      continue;  // the destructor releases it
    }
    if (debugOutput) enableDebugOutput();
    dl_iterate_phdr(keepDriverLoaded, nullptr);
    return out;
  }
  throw Error("no usable OpenGL 4.5 core context through EGL (" + why.substr(0, why.size() - 2) +
              ")");
}

HeadlessContext::~HeadlessContext() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
}

void enableDebugOutput() {
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(debugCallback, nullptr);
}

}  // namespace strata::gl
