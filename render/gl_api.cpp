#include "gl_api.hpp"

#include <cstdio>
#include <stdexcept>

namespace granular::render {

namespace {
template <class F>
void load(ProcLoader loader, F& slot, const char* name) {
  void* p = loader(name);
  if (!p) throw std::runtime_error(std::string("OpenGL entry point ") + name + " not available");
  slot = reinterpret_cast<F>(p);
}
}  // namespace

GlApi load_gl_api(ProcLoader loader) {
  GlApi g{};
#define GRANULAR_GL_LOAD(name) load(loader, g.name, "gl" #name)
  GRANULAR_GL_LOAD(GetString);
  GRANULAR_GL_LOAD(GetError);
  GRANULAR_GL_LOAD(GetIntegerv);
  GRANULAR_GL_LOAD(Viewport);
  GRANULAR_GL_LOAD(Scissor);
  GRANULAR_GL_LOAD(Enable);
  GRANULAR_GL_LOAD(Disable);
  GRANULAR_GL_LOAD(BlendFunc);
  GRANULAR_GL_LOAD(ClearColor);
  GRANULAR_GL_LOAD(Clear);
  GRANULAR_GL_LOAD(Finish);
  GRANULAR_GL_LOAD(PixelStorei);
  GRANULAR_GL_LOAD(ReadPixels);
  GRANULAR_GL_LOAD(CreateShader);
  GRANULAR_GL_LOAD(ShaderSource);
  GRANULAR_GL_LOAD(CompileShader);
  GRANULAR_GL_LOAD(GetShaderiv);
  GRANULAR_GL_LOAD(GetShaderInfoLog);
  GRANULAR_GL_LOAD(DeleteShader);
  GRANULAR_GL_LOAD(CreateProgram);
  GRANULAR_GL_LOAD(AttachShader);
  GRANULAR_GL_LOAD(LinkProgram);
  GRANULAR_GL_LOAD(GetProgramiv);
  GRANULAR_GL_LOAD(GetProgramInfoLog);
  GRANULAR_GL_LOAD(DeleteProgram);
  GRANULAR_GL_LOAD(UseProgram);
  GRANULAR_GL_LOAD(GetUniformLocation);
  GRANULAR_GL_LOAD(Uniform4f);
  GRANULAR_GL_LOAD(Uniform1f);
  GRANULAR_GL_LOAD(Uniform3f);
  GRANULAR_GL_LOAD(GenVertexArrays);
  GRANULAR_GL_LOAD(BindVertexArray);
  GRANULAR_GL_LOAD(DeleteVertexArrays);
  GRANULAR_GL_LOAD(GenBuffers);
  GRANULAR_GL_LOAD(BindBuffer);
  GRANULAR_GL_LOAD(BufferData);
  GRANULAR_GL_LOAD(DeleteBuffers);
  GRANULAR_GL_LOAD(EnableVertexAttribArray);
  GRANULAR_GL_LOAD(VertexAttribPointer);
  GRANULAR_GL_LOAD(VertexAttribDivisor);
  GRANULAR_GL_LOAD(DrawArraysInstanced);
  GRANULAR_GL_LOAD(GenFramebuffers);
  GRANULAR_GL_LOAD(BindFramebuffer);
  GRANULAR_GL_LOAD(DeleteFramebuffers);
  GRANULAR_GL_LOAD(GenRenderbuffers);
  GRANULAR_GL_LOAD(BindRenderbuffer);
  GRANULAR_GL_LOAD(RenderbufferStorage);
  GRANULAR_GL_LOAD(DeleteRenderbuffers);
  GRANULAR_GL_LOAD(FramebufferRenderbuffer);
  GRANULAR_GL_LOAD(CheckFramebufferStatus);
#undef GRANULAR_GL_LOAD
  return g;
}

void check_gl(const GlApi& gl, const std::string& where) {
  GLenum e = gl.GetError();
  if (e != GL_NO_ERROR) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%04x", e);
    throw std::runtime_error(where + ": GL error " + buf);
  }
}

}  // namespace granular::render
