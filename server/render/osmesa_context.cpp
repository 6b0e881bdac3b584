// The OSMesa back end. OSMesa needs a client buffer to make a context current; ours is a token
// 1x1 one, because every frame is drawn into the renderer's framebuffer object instead (so an
// image size change never re-binds the context).

#include <GL/osmesa.h>

#include <array>

#include "server/render/gl_context.hpp"
#include "server/render/renderer.hpp"

namespace hstsim::render {

namespace {

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw RenderError("OSMesa: cannot create an OpenGL 3.3 core context");
    make_current();
  }
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, token_.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw RenderError("OSMesa: cannot make the context current");
  }
  void* proc_address(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }
  std::string backend() const override { return "osmesa"; }

 private:
  OSMesaContext ctx_ = nullptr;
  std::array<unsigned char, 4> token_{};  // the 1x1 RGBA client buffer OSMesa insists on
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() { return std::make_unique<OsmesaContext>(); }

}  // namespace hstsim::render
