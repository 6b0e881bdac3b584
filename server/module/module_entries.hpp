#pragma once
// What the binary looks up in each module: the file's name and its entry points, one definition
// for both sides (render_module.cpp / mat_module.cpp define them in the module, the *_from_module.cpp
// files call them from the binary).

#include <string>

#include "server/codec/mat_writer.hpp"

namespace hstsim::render {
class Renderer;
}
namespace hstsim::codec {
class MatFile;
}

namespace hstsim::module {

inline constexpr const char* kRenderModule = "libhstsim_render.so";
inline constexpr const char* kRenderMake = "hstsim_render_make";
/// render::make_renderer(preferred), released; throws render::RenderError.
using RenderMake = render::Renderer* (*)(const std::string& preferred);

inline constexpr const char* kMatModule = "libhstsim_mat.so";
inline constexpr const char* kMatOpen = "hstsim_mat_open";
inline constexpr const char* kMatV73 = "hstsim_mat_v73_available";
/// codec::open_mat_file(...), released; throws std::runtime_error.
using MatOpen = codec::MatFile* (*)(const std::string& path, const std::string& header, codec::MatVersion version);
/// codec::mat_v73_available().
using MatV73 = bool (*)();

}  // namespace hstsim::module
