#pragma once
// Test support: a PNG decoded with libpng, independently of the renderer's encoder.

#include <cstdint>
#include <string>
#include <vector>

#include "server/render/theme_style.hpp"

namespace hstsim::render::test {

struct Image {
  int width = 0, height = 0;
  int bit_depth = 0;
  int color_type = -1;  // PNG_COLOR_TYPE_*
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel, rows top to bottom

  Rgba at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2], 255};
  }
};

/// Decodes 8-bit RGB or RGBA (alpha dropped); throws std::runtime_error for anything else.
Image decode_png(const std::vector<std::uint8_t>& bytes);
Image read_png(const std::string& path);
void write_png(const std::string& path, const Image& image);

/// How much of `ink` over `paper` the pixel is: the alpha of the blend that comes closest
/// (0 = paper, 1 = ink), or -1 when the pixel is not near that blend at all (another colour).
double blend_alpha(Rgba pixel, Rgba ink, Rgba paper);

/// The largest blend_alpha of `ink` over `paper` in the square of `radius` around (x, y).
double max_alpha_near(const Image& img, double x, double y, Rgba ink, Rgba paper, int radius = 1);

}  // namespace hstsim::render::test
