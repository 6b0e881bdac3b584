// libhstsim_render.so: the renderer, OSMesa/EGL and what they pull in, loaded by the binary on
// the first snapshot or plot.

#include <type_traits>

#include "server/module/module_entries.hpp"
#include "server/render/renderer.hpp"

extern "C" __attribute__((visibility("default"))) hstsim::render::Renderer* hstsim_render_make(const std::string& preferred) {
  static_assert(std::is_same_v<decltype(&hstsim_render_make), hstsim::module::RenderMake>);
  return hstsim::render::make_renderer(preferred).release();
}
