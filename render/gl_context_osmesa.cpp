// OSMesa backend: OSMesaCreateContextAttribs asking for a 4.5 core profile (llvmpipe).
#include <memory>
#include <stdexcept>
#include <vector>

#include "gl_context.hpp"

#ifdef GRANULAR_HAVE_OSMESA
#include <GL/osmesa.h>

namespace granular::render {
namespace {

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() {
    const int attrs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 4,
                         OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
    ctx_ = OSMesaCreateContextAttribs(attrs, nullptr);
    if (!ctx_) throw std::runtime_error("osmesa: OSMesaCreateContextAttribs(4.5 core) failed");
    make_current();
  }
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
  ProcLoader loader() const override { return [](const char* n) { return reinterpret_cast<void*>(OSMesaGetProcAddress(n)); }; }
  Backend backend() const override { return Backend::osmesa; }
  void make_current() override {
    // The default framebuffer is never drawn to (the renderer uses its own FBO), so a
    // 1x1 buffer is enough to make the context current.
    if (!OSMesaMakeCurrent(ctx_, pixel_.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("osmesa: OSMesaMakeCurrent failed");
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> pixel_ = std::vector<unsigned char>(4);
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context() { return std::make_unique<OsmesaContext>(); }

}  // namespace granular::render
#else
namespace granular::render {
std::unique_ptr<GlContext> create_osmesa_context() {
  throw std::runtime_error("osmesa: this build has no OSMesa (use --backend egl)");
}
}  // namespace granular::render
#endif
