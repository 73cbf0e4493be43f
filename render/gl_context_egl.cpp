// EGL backend: the Mesa surfaceless platform (no display, no window, no GPU needed; Mesa
// falls back to llvmpipe), a desktop OpenGL 4.5 core context made current without a surface.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "gl_context.hpp"

namespace granular::render {
namespace {

std::string egl_error(const char* what) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", eglGetError());
  return std::string("egl: ") + what + " failed (EGL error " + buf + ")";
}

class EglContext final : public GlContext {
 public:
  EglContext() {
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw std::runtime_error("egl: eglGetPlatformDisplayEXT not available");
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) throw std::runtime_error(egl_error("surfaceless display"));
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) throw std::runtime_error(egl_error("eglInitialize"));
    if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error(egl_error("eglBindAPI(OpenGL)"));
    const EGLint attrs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_NONE};
    // EGL_KHR_no_config_context: the context needs no config because it has no surface.
    context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attrs);
    if (context_ == EGL_NO_CONTEXT) {
      eglTerminate(display_);
      throw std::runtime_error(egl_error("eglCreateContext(4.5 core)"));
    }
    make_current();
  }
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
  // EGL 1.5 returns core entry points too (EGL_KHR_get_all_proc_addresses).
  ProcLoader loader() const override { return [](const char* n) { return reinterpret_cast<void*>(eglGetProcAddress(n)); }; }
  Backend backend() const override { return Backend::egl; }
  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw std::runtime_error(egl_error("eglMakeCurrent(surfaceless)"));
  }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> create_egl_context() { return std::make_unique<EglContext>(); }

}  // namespace granular::render
