#include "server/render/png_encoder.hpp"

#include <png.h>
#include <zlib.h>

#include <cstdio>
#include <string>

#include "server/render/renderer.hpp"

namespace hstsim::render {

namespace {

struct Sink {
  std::vector<std::uint8_t>* out;
  char message[200];
};

void write_bytes(png_structp png, png_bytep data, png_size_t n) {
  auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
  sink->out->insert(sink->out->end(), data, data + n);
}
void flush_nothing(png_structp) {}

void on_error(png_structp png, png_const_charp msg) {
  auto* sink = static_cast<Sink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", msg);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

// No C++ object with a destructor lives in this frame past setjmp, so the longjmp out of
// libpng skips nothing.
bool encode(Sink& sink, png_bytep* rows, int width, int height) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
  if (!png) {
    std::snprintf(sink.message, sizeof sink.message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_set_write_fn(png, &sink, write_bytes, flush_nothing);
  // Measured on a 1280x720 plot: the UP filter with zlib level 1 encodes in 5 ms, a quarter of
  // libpng's default (level 6, adaptive filters: 19 ms), for a file 25 % larger (60 kB vs 48 kB).
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  png_set_filler(png, 0, PNG_FILLER_AFTER);  // the input rows are RGBA: drop A
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_png_rgb(const std::uint8_t* rgba, int width, int height, bool bottom_up) {
  std::vector<std::uint8_t> out;
  out.reserve(static_cast<std::size_t>(width) * height / 4);
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  const std::size_t stride = static_cast<std::size_t>(width) * 4;
  for (int r = 0; r < height; ++r) {
    const int src = bottom_up ? height - 1 - r : r;
    rows[static_cast<std::size_t>(r)] = const_cast<png_bytep>(rgba + stride * static_cast<std::size_t>(src));
  }
  Sink sink{&out, {}};
  if (!encode(sink, rows.data(), width, height)) throw RenderError(std::string("PNG encoding failed: ") + sink.message);
  return out;
}

}  // namespace hstsim::render
