#include "render/egl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>
#include <link.h>

#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>

namespace ho2::mujoco {
namespace {

[[noreturn]] void fail(const std::string& what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
  throw std::runtime_error("offscreen rendering: " + what + " (EGL error " + code +
                           "); rendering without a display needs EGL with Mesa's llvmpipe: "
                           "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri");
}

template <class F>
F egl_function(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}

#if defined(__SANITIZE_ADDRESS__)
// eglTerminate unloads Mesa's DRI driver, and what the driver allocated for itself
// and never freed then looks lost to LeakSanitizer, with no module left to name or
// suppress: AddressSanitizer builds keep every loaded *_dri.so for the process's life.
void keep_dri_drivers_loaded() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void*) {
        const std::string name = info->dlpi_name ? info->dlpi_name : "";
        if (name.size() > 7 && name.compare(name.size() - 7, 7, "_dri.so") == 0)
          dlopen(name.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
        return 0;
      },
      nullptr);
}
#endif

EGLDisplay open_display() {
  // MuJoCo's GL loader looks for eglGetProcAddress in the global symbol scope, which a
  // plugin's own dependencies are not part of: promote libEGL there.
  if (!dlopen("libEGL.so.1", RTLD_NOW | RTLD_GLOBAL)) fail("libEGL.so.1 cannot be loaded");
  const auto platform_display = egl_function<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!platform_display) fail("EGL lacks eglGetPlatformDisplayEXT");
  EGLDisplay display = platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) {
    const auto query_devices = egl_function<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
    EGLDeviceEXT device;
    EGLint count = 0;
    if (query_devices && query_devices(1, &device, &count) && count > 0)
      display = platform_display(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
  }
  if (display == EGL_NO_DISPLAY) fail("no surfaceless EGL display and no EGL device");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) fail("eglInitialize failed");
#if defined(__SANITIZE_ADDRESS__)
  keep_dri_drivers_loaded();
#endif
  return display;
}

// The process's display, opened by its first context and terminated with its last.
std::mutex g_display_mutex;
EGLDisplay g_display = EGL_NO_DISPLAY;
int g_contexts = 0;

EGLDisplay acquire_display() {
  std::lock_guard lock(g_display_mutex);
  if (g_contexts == 0) g_display = open_display();
  ++g_contexts;
  return g_display;
}

void release_display() {
  std::lock_guard lock(g_display_mutex);
  if (--g_contexts == 0) {
    eglTerminate(g_display);
    g_display = EGL_NO_DISPLAY;
  }
}

}  // namespace

EglContext::EglContext() : display_(acquire_display()) {
  const EGLint attributes[] = {EGL_RED_SIZE,     8, EGL_GREEN_SIZE,   8,  EGL_BLUE_SIZE,       8,
                               EGL_ALPHA_SIZE,   8, EGL_DEPTH_SIZE,   24, EGL_STENCIL_SIZE,    8,
                               EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,     EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint configs = 0;
  try {
    if (!eglChooseConfig(display_, attributes, &config, 1, &configs) || configs < 1)
      fail("no RGBA8 config with depth, stencil and pbuffers");
    if (!eglBindAPI(EGL_OPENGL_API)) fail("desktop OpenGL is not available through EGL");
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) fail("eglCreateContext failed");
  } catch (...) {
    if (context_ != nullptr && context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    release_display();
    throw;
  }
}

EglContext::~EglContext() {
  eglDestroyContext(display_, context_);
  release_display();
}

EglContext::Binding::Binding(const EglContext& context) : context_(context) {
  // Surfaceless: MuJoCo renders into its own offscreen framebuffer.
  if (!eglMakeCurrent(context_.display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_.context_)) fail("eglMakeCurrent failed");
}

EglContext::Binding::~Binding() { eglMakeCurrent(context_.display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

}  // namespace ho2::mujoco
