#include "server/render/gl_api.hpp"

#include "server/render/renderer.hpp"

namespace hstsim::render {

GlApi GlApi::load(const GlContext& context) {
  GlApi gl;
#define HSTSIM_GL_LOAD(type, name)                                                          \
  gl.name = reinterpret_cast<type>(context.proc_address("gl" #name));                       \
  if (!gl.name) throw RenderError(context.backend() + ": the GL entry point gl" #name " is missing");
  HSTSIM_GL_FUNCTIONS(HSTSIM_GL_LOAD)
#undef HSTSIM_GL_LOAD
  return gl;
}

}  // namespace hstsim::render
