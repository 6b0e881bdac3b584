#pragma once
// The one seam between the renderer and the window-system-free GL providers. A back end only
// creates a context, makes it current and hands out entry points; everything drawn goes to a
// framebuffer object the renderer owns, so no back end needs a default framebuffer of any size.
//
// Back ends, side by side (one file each):
//   osmesa_context.cpp  OSMesa (Mesa's off-screen library; Debian bookworm ships Mesa 22.3).
//   egl_context.cpp     EGL on the surfaceless platform (EGL_MESA_platform_surfaceless with
//                       EGL_KHR_surfaceless_context), for Mesa >= 25.1 where OSMesa is gone.
// Both ask for an OpenGL 3.3 core profile; on a machine without a GPU both end up in llvmpipe.

#include <memory>
#include <string>

namespace hstsim::render {

/// An OpenGL (>= 3.3 core) context. Not thread-safe: one thread at a time makes it current and
/// draws; a context current on one thread must not be made current on another.
class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Binds the context to the calling thread. Throws RenderError.
  virtual void make_current() = 0;
  /// The address of a GL entry point of this context, or nullptr.
  virtual void* proc_address(const char* name) const = 0;
  /// "osmesa" or "egl".
  virtual std::string backend() const = 0;
};

/// Each throws RenderError with the reason when the back end is unavailable.
std::unique_ptr<GlContext> make_osmesa_context();
std::unique_ptr<GlContext> make_egl_context();
/// False when this build was configured without EGL (make_egl_context then always throws).
bool egl_backend_compiled();

}  // namespace hstsim::render
