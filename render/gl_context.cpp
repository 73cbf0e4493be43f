#include "gl_context.hpp"

#include <cstdlib>
#include <stdexcept>

namespace granular::render {

std::unique_ptr<GlContext> create_osmesa_context();  // gl_context_osmesa.cpp
std::unique_ptr<GlContext> create_egl_context();     // gl_context_egl.cpp

Backend parse_backend(const std::string& name) {
  if (name == "osmesa") return Backend::osmesa;
  if (name == "egl") return Backend::egl;
  throw std::invalid_argument("unknown render backend '" + name + "' (choose osmesa or egl)");
}

std::string backend_name(Backend b) { return b == Backend::osmesa ? "osmesa" : "egl"; }

bool backend_available(Backend b) {
#ifdef GRANULAR_HAVE_OSMESA
  (void)b;
  return true;
#else
  return b == Backend::egl;
#endif
}

Backend default_backend() {
  if (const char* env = std::getenv(kBackendEnv); env && *env) return parse_backend(env);
  return backend_available(Backend::osmesa) ? Backend::osmesa : Backend::egl;
}

std::unique_ptr<GlContext> create_context(Backend b) {
  if (!backend_available(b))
    throw std::runtime_error("render backend " + backend_name(b) + " was not built (OSMesa not found)");
  return b == Backend::osmesa ? create_osmesa_context() : create_egl_context();
}

}  // namespace granular::render
