#pragma once
// PNG encoding with libpng: 8-bit RGB (the alpha channel of the frame is dropped; the figure
// is opaque). Tuned for plots: large flat areas, so a fast zlib level loses little size.

#include <cstdint>
#include <vector>

namespace hstsim::render {

/// Encodes `height` rows of `width` RGBA pixels (4 bytes each, rows packed). `bottom_up`: the
/// first row in memory is the image's bottom row (what glReadPixels returns). Throws RenderError.
std::vector<std::uint8_t> encode_png_rgb(const std::uint8_t* rgba, int width, int height, bool bottom_up);

}  // namespace hstsim::render
