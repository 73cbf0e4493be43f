// The OpenGL 4.5 core entry points the renderer uses, loaded through the context's own
// GetProcAddress. Calling through this table (instead of linking gl* symbols) keeps the
// OSMesa and EGL backends from fighting over which libGL the symbols resolve to.
#pragma once
#include <GL/glcorearb.h>

#include <string>

namespace granular::render {

using ProcLoader = void* (*)(const char* name);

struct GlApi {
  PFNGLGETSTRINGPROC GetString;
  PFNGLGETERRORPROC GetError;
  PFNGLGETINTEGERVPROC GetIntegerv;
  PFNGLVIEWPORTPROC Viewport;
  PFNGLSCISSORPROC Scissor;
  PFNGLENABLEPROC Enable;
  PFNGLDISABLEPROC Disable;
  PFNGLBLENDFUNCPROC BlendFunc;
  PFNGLCLEARCOLORPROC ClearColor;
  PFNGLCLEARPROC Clear;
  PFNGLFINISHPROC Finish;
  PFNGLPIXELSTOREIPROC PixelStorei;
  PFNGLREADPIXELSPROC ReadPixels;
  PFNGLCREATESHADERPROC CreateShader;
  PFNGLSHADERSOURCEPROC ShaderSource;
  PFNGLCOMPILESHADERPROC CompileShader;
  PFNGLGETSHADERIVPROC GetShaderiv;
  PFNGLGETSHADERINFOLOGPROC GetShaderInfoLog;
  PFNGLDELETESHADERPROC DeleteShader;
  PFNGLCREATEPROGRAMPROC CreateProgram;
  PFNGLATTACHSHADERPROC AttachShader;
  PFNGLLINKPROGRAMPROC LinkProgram;
  PFNGLGETPROGRAMIVPROC GetProgramiv;
  PFNGLGETPROGRAMINFOLOGPROC GetProgramInfoLog;
  PFNGLDELETEPROGRAMPROC DeleteProgram;
  PFNGLUSEPROGRAMPROC UseProgram;
  PFNGLGETUNIFORMLOCATIONPROC GetUniformLocation;
  PFNGLUNIFORM4FPROC Uniform4f;
  PFNGLUNIFORM1FPROC Uniform1f;
  PFNGLUNIFORM3FPROC Uniform3f;
  PFNGLGENVERTEXARRAYSPROC GenVertexArrays;
  PFNGLBINDVERTEXARRAYPROC BindVertexArray;
  PFNGLDELETEVERTEXARRAYSPROC DeleteVertexArrays;
  PFNGLGENBUFFERSPROC GenBuffers;
  PFNGLBINDBUFFERPROC BindBuffer;
  PFNGLBUFFERDATAPROC BufferData;
  PFNGLDELETEBUFFERSPROC DeleteBuffers;
  PFNGLENABLEVERTEXATTRIBARRAYPROC EnableVertexAttribArray;
  PFNGLVERTEXATTRIBPOINTERPROC VertexAttribPointer;
  PFNGLVERTEXATTRIBDIVISORPROC VertexAttribDivisor;
  PFNGLDRAWARRAYSINSTANCEDPROC DrawArraysInstanced;
  PFNGLGENFRAMEBUFFERSPROC GenFramebuffers;
  PFNGLBINDFRAMEBUFFERPROC BindFramebuffer;
  PFNGLDELETEFRAMEBUFFERSPROC DeleteFramebuffers;
  PFNGLGENRENDERBUFFERSPROC GenRenderbuffers;
  PFNGLBINDRENDERBUFFERPROC BindRenderbuffer;
  PFNGLRENDERBUFFERSTORAGEPROC RenderbufferStorage;
  PFNGLDELETERENDERBUFFERSPROC DeleteRenderbuffers;
  PFNGLFRAMEBUFFERRENDERBUFFERPROC FramebufferRenderbuffer;
  PFNGLCHECKFRAMEBUFFERSTATUSPROC CheckFramebufferStatus;
};

// Loads every entry point; throws std::runtime_error naming the first one missing.
GlApi load_gl_api(ProcLoader loader);

// Throws std::runtime_error("<where>: GL error 0x...") if the GL error flag is set.
void check_gl(const GlApi& gl, const std::string& where);

}  // namespace granular::render
