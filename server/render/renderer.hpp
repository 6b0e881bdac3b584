#pragma once
// Off-screen rendering of a Figure to PNG. One Renderer owns one GL context (OSMesa, or an EGL
// surfaceless context as the second back end) and must be used from one thread only; create it
// once and reuse it (Mesa 22.3 leaks memory for every context created and destroyed).

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/render/figure.hpp"

namespace hstsim::render {

/// Rendering failed (no context, GL error, encoding error); the message says why.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  /// Draws the figure and returns the PNG file's bytes. Throws RenderError.
  virtual std::vector<std::uint8_t> render_png(const Figure& figure, const RenderOptions& options) = 0;
  /// "osmesa" or "egl".
  virtual std::string backend() const = 0;
};

/// The first back end that works, in order: `preferred` ("osmesa", "egl", or "" for OSMesa then
/// EGL). Throws RenderError if none does.
std::unique_ptr<Renderer> make_renderer(const std::string& preferred = "");

}  // namespace hstsim::render
