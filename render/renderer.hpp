// Draws a Scene with OpenGL 4.5 core into an off-screen framebuffer and reads it back.
// One Renderer holds one context, its programs and buffers, so `--all` reuses them for
// every frame of a movie.
#pragma once
#include <memory>
#include <string>

#include "gl_context.hpp"
#include "image.hpp"
#include "scene.hpp"

namespace granular::render {

class Renderer {
 public:
  explicit Renderer(Backend backend);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  Image draw(const Scene& scene);
  Backend backend() const { return context_->backend(); }
  std::string gl_renderer() const;  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  struct Pipeline {
    unsigned program = 0, vao = 0;
  };
  Pipeline make_pipeline(const char* vertex, const char* fragment, int attrib1_size,
                         int stride, int attrib2_offset);
  void resize(int width, int height);
  void upload(const void* data, std::size_t bytes);
  void set_view(const Pipeline& p, float sx, float sy, float ox, float oy, float px);

  std::unique_ptr<GlContext> context_;
  GlApi gl_{};
  unsigned quad_ = 0, instances_ = 0, fbo_ = 0, colour_ = 0;
  int width_ = 0, height_ = 0;
  Pipeline disk_, arrow_, rect_;
};

}  // namespace granular::render
