#pragma once
// Off-screen rendering of a Figure to PNG. One Renderer owns one GL context (OSMesa, or an EGL
// surfaceless context as the second back end) and must be used from one thread only; create it
// once and reuse it (Mesa 22.3 leaks memory for every context created and destroyed).
//
// Threading: the server owns one Renderer on one render thread and queues snapshot requests to
// it; nothing else touches it. A Renderer may be created on one thread and then handed to the
// render thread before its first frame, but two threads must never call it at the same time
// (a second concurrent call throws RenderError rather than corrupting the context).

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/render/figure.hpp"
#include "server/render/figure_layout.hpp"

namespace hstsim::render {

/// Rendering failed (no context, GL error, encoding error); the message says why.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A frame: the PNG file's bytes and the layout it was drawn with (plot rectangles, axis
/// ranges, the data-to-pixel mapping).
struct RenderResult {
  std::vector<std::uint8_t> png;
  FigureLayout layout;
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  /// Draws the figure and returns the PNG file's bytes. Throws RenderError.
  virtual std::vector<std::uint8_t> render_png(const Figure& figure, const RenderOptions& options) = 0;
  /// The same, with the layout. Throws RenderError.
  virtual RenderResult render(const Figure& figure, const RenderOptions& options) = 0;
  /// "osmesa" or "egl".
  virtual std::string backend() const = 0;
};

/// The first back end that works, in order: `preferred` ("osmesa", "egl", or "" for OSMesa then
/// EGL). When `preferred` is empty, the environment variable HSTSIM_RENDER_BACKEND may name one.
/// Throws RenderError if none works (the message lists why each failed), or for an unknown name.
std::unique_ptr<Renderer> make_renderer(const std::string& preferred = "");

}  // namespace hstsim::render
