// The EGL back end: a display on Mesa's surfaceless platform, a configless desktop-GL 3.3 core
// context, made current with no surface at all (EGL_KHR_surfaceless_context). Mesa 25.1 removed
// OSMesa; this is what replaces it. Without /dev/dri, Mesa's surfaceless platform falls back to
// its software rasteriser (llvmpipe), the same one OSMesa uses.

#include "server/render/gl_context.hpp"
#include "server/render/renderer.hpp"

#ifdef HSTSIM_HAVE_EGL

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>

namespace hstsim::render {

namespace {

std::string egl_error_text(const char* what) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "EGL: %s (error 0x%04x)", what, static_cast<unsigned>(eglGetError()));
  return buf;
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

class EglContext final : public GlContext {
 public:
  EglContext() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_extension(client, "EGL_MESA_platform_surfaceless"))
      throw RenderError("EGL: the surfaceless platform (EGL_MESA_platform_surfaceless) is not available");
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw RenderError("EGL: eglGetPlatformDisplayEXT is missing");
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) throw RenderError(egl_error_text("no surfaceless display"));
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) throw RenderError(egl_error_text("cannot initialise the display"));
    try {
      const char* ext = eglQueryString(display_, EGL_EXTENSIONS);
      if (!has_extension(ext, "EGL_KHR_surfaceless_context"))
        throw RenderError("EGL: EGL_KHR_surfaceless_context is not supported");
      if (!has_extension(ext, "EGL_KHR_no_config_context") && !has_extension(ext, "EGL_MESA_configless_context"))
        throw RenderError("EGL: configless contexts are not supported");
      if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError(egl_error_text("desktop OpenGL is not available"));
      const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
      context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
      if (context_ == EGL_NO_CONTEXT) throw RenderError(egl_error_text("cannot create an OpenGL 3.3 core context"));
      make_current();
    } catch (...) {
      release();
      throw;
    }
  }
  ~EglContext() override { release(); }
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw RenderError(egl_error_text("cannot make the context current"));
  }
  void* proc_address(const char* name) const override { return reinterpret_cast<void*>(eglGetProcAddress(name)); }
  std::string backend() const override { return "egl"; }

 private:
  // The display stays initialised: EGL hands every caller in the process the same display, and
  // eglTerminate is not reference-counted, so terminating it here would pull the rug from under
  // any other Renderer's context (it would also unload Mesa's driver, which hides the driver's
  // frames from LeakSanitizer; see tests/lsan.supp).
  void release() {
    if (context_ != EGL_NO_CONTEXT) {
      if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
      context_ = EGL_NO_CONTEXT;
    }
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> make_egl_context() { return std::make_unique<EglContext>(); }
bool egl_backend_compiled() { return true; }

}  // namespace hstsim::render

#else

namespace hstsim::render {
std::unique_ptr<GlContext> make_egl_context() {
  throw RenderError("EGL: this build of hstsim was configured without EGL (install libegl-dev and reconfigure)");
}
bool egl_backend_compiled() { return false; }
}  // namespace hstsim::render

#endif
