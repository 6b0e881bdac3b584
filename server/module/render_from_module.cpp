// The hstsim binary's make_renderer: the render module's, opened on the first call. It replaces,
// at link time, the one of server/render/gl_renderer.cpp (which the module holds), so that the
// binary links neither OSMesa nor EGL.

#include <memory>

#include "server/module/module_entries.hpp"
#include "server/module/module_loader.hpp"
#include "server/render/renderer.hpp"

namespace hstsim::render {

std::unique_ptr<Renderer> make_renderer(const std::string& preferred) {
  const auto make = reinterpret_cast<module::RenderMake>(module::module_symbol(module::kRenderModule, module::kRenderMake));
  return std::unique_ptr<Renderer>(make(preferred));
}

}  // namespace hstsim::render
