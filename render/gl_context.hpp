// One small interface over the ways to get an OpenGL 4.5 core context without a display.
// OSMesa is the default on Mesa 22.3 (Debian 12); Mesa 25.1 removed OSMesa, so the EGL
// surfaceless platform keeps the renderer working on newer systems.
#pragma once
#include <memory>
#include <string>

#include "gl_api.hpp"

namespace granular::render {

enum class Backend { osmesa, egl };

// The environment variable that picks the backend when --backend is not given.
inline constexpr const char* kBackendEnv = "GRANULAR_RENDER_BACKEND";

// "osmesa" or "egl"; anything else throws std::invalid_argument listing the choices.
Backend parse_backend(const std::string& name);
std::string backend_name(Backend b);
// The backend named by GRANULAR_RENDER_BACKEND, else the default (OSMesa when built in).
Backend default_backend();
bool backend_available(Backend b);

// A current OpenGL 4.5 core context. Rendering goes into framebuffer objects owned by the
// renderer, so the context needs no window-system surface of a useful size.
class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual ProcLoader loader() const = 0;
  virtual Backend backend() const = 0;
  // Makes this context current on the calling thread (done once at creation).
  virtual void make_current() = 0;
};

// Throws std::runtime_error saying which backend failed and why.
std::unique_ptr<GlContext> create_context(Backend b);

}  // namespace granular::render
