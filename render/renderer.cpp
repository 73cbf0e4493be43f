#include "renderer.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "shaders.hpp"

namespace granular::render {

namespace {

unsigned compile(const GlApi& gl, GLenum kind, const char* source) {
  GLuint s = gl.CreateShader(kind);
  gl.ShaderSource(s, 1, &source, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    gl.DeleteShader(s);
    throw std::runtime_error(std::string("render: shader does not compile: ") + log);
  }
  return s;
}

}  // namespace

Renderer::Renderer(Backend backend) : context_(create_context(backend)) {
  gl_ = load_gl_api(context_->loader());
  static constexpr float corners[] = {-1, -1, 1, -1, -1, 1, 1, 1};
  gl_.GenBuffers(1, &quad_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, quad_);
  gl_.BufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  gl_.GenBuffers(1, &instances_);
  disk_ = make_pipeline(shaders::kDiskVertex, shaders::kDiskFragment, 3, sizeof(Disk), offsetof(Disk, fill));
  arrow_ = make_pipeline(shaders::kArrowVertex, shaders::kArrowFragment, 4, sizeof(Arrow), offsetof(Arrow, colour));
  rect_ = make_pipeline(shaders::kRectVertex, shaders::kRectFragment, 4, sizeof(Rect), offsetof(Rect, colour));
  check_gl(gl_, "render: setting up pipelines");
}

Renderer::~Renderer() {
  for (Pipeline* p : {&disk_, &arrow_, &rect_}) {
    gl_.DeleteProgram(p->program);
    gl_.DeleteVertexArrays(1, &p->vao);
  }
  gl_.DeleteBuffers(1, &quad_);
  gl_.DeleteBuffers(1, &instances_);
  if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
  if (colour_) gl_.DeleteRenderbuffers(1, &colour_);
}

std::string Renderer::gl_renderer() const {
  return reinterpret_cast<const char*>(gl_.GetString(GL_RENDERER));
}

// Attribute 0: the quad corner (per vertex); 1 and 2: the instance (divisor 1).
Renderer::Pipeline Renderer::make_pipeline(const char* vertex, const char* fragment, int attrib1_size,
                                           int stride, int attrib2_offset) {
  Pipeline p;
  GLuint vs = compile(gl_, GL_VERTEX_SHADER, vertex), fs = compile(gl_, GL_FRAGMENT_SHADER, fragment);
  p.program = gl_.CreateProgram();
  gl_.AttachShader(p.program, vs);
  gl_.AttachShader(p.program, fs);
  gl_.LinkProgram(p.program);
  gl_.DeleteShader(vs);
  gl_.DeleteShader(fs);
  GLint ok = 0;
  gl_.GetProgramiv(p.program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl_.GetProgramInfoLog(p.program, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("render: program does not link: ") + log);
  }
  gl_.GenVertexArrays(1, &p.vao);
  gl_.BindVertexArray(p.vao);
  gl_.BindBuffer(GL_ARRAY_BUFFER, quad_);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  gl_.BindBuffer(GL_ARRAY_BUFFER, instances_);
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, attrib1_size, GL_FLOAT, GL_FALSE, stride, nullptr);
  gl_.VertexAttribDivisor(1, 1);
  gl_.EnableVertexAttribArray(2);
  gl_.VertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(std::intptr_t(attrib2_offset)));
  gl_.VertexAttribDivisor(2, 1);
  gl_.BindVertexArray(0);
  return p;
}

void Renderer::resize(int width, int height) {
  if (width == width_ && height == height_) return;
  GLint max = 0;
  gl_.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max);
  if (width > max || height > max)
    throw std::invalid_argument("render: image " + std::to_string(width) + " x " + std::to_string(height) +
                                " exceeds the OpenGL limit of " + std::to_string(max) + " pixels a side");
  if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
  if (colour_) gl_.DeleteRenderbuffers(1, &colour_);
  gl_.GenRenderbuffers(1, &colour_);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, colour_);
  gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  gl_.GenFramebuffers(1, &fbo_);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
  if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("render: off-screen framebuffer incomplete");
  width_ = width;
  height_ = height;
}

void Renderer::upload(const void* data, std::size_t bytes) {
  gl_.BindBuffer(GL_ARRAY_BUFFER, instances_);
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), data, GL_STREAM_DRAW);
}

void Renderer::set_view(const Pipeline& p, float sx, float sy, float ox, float oy, float px) {
  gl_.UseProgram(p.program);
  gl_.Uniform4f(gl_.GetUniformLocation(p.program, "u_xform"), sx, sy, ox, oy);
  if (GLint loc = gl_.GetUniformLocation(p.program, "u_px"); loc >= 0) gl_.Uniform1f(loc, px);
}

Image Renderer::draw(const Scene& s) {
  context_->make_current();
  resize(s.width, s.height);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl_.Disable(GL_DEPTH_TEST);
  gl_.Enable(GL_BLEND);
  gl_.BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied colours
  gl_.Viewport(0, 0, s.width, s.height);
  gl_.ClearColor(kBackground[0], kBackground[1], kBackground[2], kBackground[3]);
  gl_.Clear(GL_COLOR_BUFFER_BIT);

  for (const PanelScene& p : s.panels) {
    const PixelRect& b = p.box;
    const float L = float(p.box_length), px = L / float(b.w);
    gl_.Viewport(b.x, b.y, b.w, b.h);
    gl_.Enable(GL_SCISSOR_TEST);
    gl_.Scissor(b.x, b.y, b.w, b.h);
    const float rim = std::clamp(0.05f / px, 1.0f, 3.0f) * px;  // 5% of sigma_0, 1..3 pixels
    set_view(disk_, 2 / L, 2 / L, -1, -1, px);
    gl_.Uniform4f(gl_.GetUniformLocation(disk_.program, "u_outline"), kOutline[0], kOutline[1], kOutline[2], 1);
    gl_.Uniform1f(gl_.GetUniformLocation(disk_.program, "u_rim"), rim);
    upload(p.disks.data(), p.disks.size() * sizeof(Disk));
    gl_.BindVertexArray(disk_.vao);
    gl_.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(p.disks.size()));

    set_view(arrow_, 2 / L, 2 / L, -1, -1, px);
    gl_.Uniform3f(gl_.GetUniformLocation(arrow_.program, "u_shape"), s.shaft_half_width_px * px,
                  s.head_half_width_px * px, s.head_length_px * px);
    upload(p.arrows.data(), p.arrows.size() * sizeof(Arrow));
    gl_.BindVertexArray(arrow_.vao);
    gl_.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(p.arrows.size()));
  }

  // Labels, frames, legends: pixel coordinates over the whole image.
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Viewport(0, 0, s.width, s.height);
  const float sx = 2.0f / float(s.width), sy = 2.0f / float(s.height);
  set_view(rect_, sx, sy, -1, -1, 1);
  upload(s.rects.data(), s.rects.size() * sizeof(Rect));
  gl_.BindVertexArray(rect_.vao);
  gl_.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(s.rects.size()));
  set_view(arrow_, sx, sy, -1, -1, 1);
  gl_.Uniform3f(gl_.GetUniformLocation(arrow_.program, "u_shape"), s.shaft_half_width_px,
                s.head_half_width_px, s.head_length_px);
  upload(s.legend_arrows.data(), s.legend_arrows.size() * sizeof(Arrow));
  gl_.BindVertexArray(arrow_.vao);
  gl_.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(s.legend_arrows.size()));
  gl_.BindVertexArray(0);

  Image out;
  out.width = s.width;
  out.height = s.height;
  out.rgba.resize(std::size_t(s.width) * std::size_t(s.height) * 4);
  std::vector<std::uint8_t> bottom_up(out.rgba.size());
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl_.ReadPixels(0, 0, s.width, s.height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  check_gl(gl_, "render: drawing the frame");
  const std::size_t row = std::size_t(s.width) * 4;
  for (int r = 0; r < s.height; ++r)
    std::copy_n(bottom_up.data() + std::size_t(s.height - 1 - r) * row, row, out.rgba.data() + std::size_t(r) * row);
  return out;
}

}  // namespace granular::render
