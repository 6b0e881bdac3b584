#pragma once
// The GL entry points the renderer calls, loaded through the context's own proc-address
// function. Nothing links libGL/libOpenGL directly: OSMesa and GLVND's libOpenGL export the
// same gl* symbols, and which one a direct call would reach would depend on link order. Members
// keep GL's names without the "gl" prefix (gl.Clear(...)) so calls read like the GL spec.

#include <GL/glcorearb.h>

#include "server/render/gl_context.hpp"

namespace hstsim::render {

#define HSTSIM_GL_FUNCTIONS(X)                                                                  \
  X(PFNGLGETERRORPROC, GetError)                                                                \
  X(PFNGLGETSTRINGPROC, GetString)                                                              \
  X(PFNGLVIEWPORTPROC, Viewport)                                                                \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                                            \
  X(PFNGLCLEARPROC, Clear)                                                                      \
  X(PFNGLENABLEPROC, Enable)                                                                    \
  X(PFNGLDISABLEPROC, Disable)                                                                  \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                                              \
  X(PFNGLSCISSORPROC, Scissor)                                                                  \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                                            \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                                          \
  X(PFNGLFINISHPROC, Finish)                                                                    \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                                                  \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                                  \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)                                  \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                                    \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                                            \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                                                \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                                                \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                                          \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                                          \
  X(PFNGLCREATESHADERPROC, CreateShader)                                                        \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                                        \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                                      \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                                          \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                                \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                                        \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                                      \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                                        \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                                          \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                                        \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                              \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                                            \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                                      \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                                            \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                                              \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                                              \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                                  \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                                  \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                                            \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                                            \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                                            \
  X(PFNGLBUFFERDATAPROC, BufferData)                                                            \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                                      \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                                          \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                                  \
  X(PFNGLGENTEXTURESPROC, GenTextures)                                                          \
  X(PFNGLBINDTEXTUREPROC, BindTexture)                                                          \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                                            \
  X(PFNGLTEXSUBIMAGE2DPROC, TexSubImage2D)                                                      \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                                      \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)                                                    \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                                      \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)

/// The table of entry points of one context. Valid while that context is current.
struct GlApi {
#define HSTSIM_GL_MEMBER(type, name) type name = nullptr;
  HSTSIM_GL_FUNCTIONS(HSTSIM_GL_MEMBER)
#undef HSTSIM_GL_MEMBER

  /// Loads every entry point; throws RenderError naming the first one missing.
  static GlApi load(const GlContext& context);
};

}  // namespace hstsim::render
