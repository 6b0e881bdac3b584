#include "png_image.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace hstsim::render::test {

Image decode_png(const std::vector<std::uint8_t>& bytes) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) throw std::runtime_error("not a PNG file");
  // The IHDR fields as stored, before the simplified API converts anything.
  Image out;
  auto be32 = [&](std::size_t at) {
    return static_cast<int>((bytes[at] << 24) | (bytes[at + 1] << 16) | (bytes[at + 2] << 8) | bytes[at + 3]);
  };
  if (bytes.size() < 33 || std::memcmp(&bytes[12], "IHDR", 4) != 0) throw std::runtime_error("no IHDR chunk first");
  out.width = be32(16);
  out.height = be32(20);
  out.bit_depth = bytes[24];
  out.color_type = bytes[25];
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()))
    throw std::runtime_error(std::string("libpng: ") + img.message);
  img.format = PNG_FORMAT_RGB;
  out.rgb.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr)) {
    png_image_free(&img);
    throw std::runtime_error(std::string("libpng: ") + img.message);
  }
  if (static_cast<int>(img.width) != out.width || static_cast<int>(img.height) != out.height)
    throw std::runtime_error("IHDR and decoded size differ");
  return out;
}

Image read_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return decode_png(bytes);
}

void write_png(const std::string& path, const Image& image) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(image.width);
  img.height = static_cast<png_uint_32>(image.height);
  img.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&img, path.c_str(), 0, image.rgb.data(), 0, nullptr))
    throw std::runtime_error("cannot write " + path + ": " + img.message);
}

double blend_alpha(Rgba p, Rgba ink, Rgba paper) {
  const double d[3] = {double(ink.r) - paper.r, double(ink.g) - paper.g, double(ink.b) - paper.b};
  const double q[3] = {double(p.r) - paper.r, double(p.g) - paper.g, double(p.b) - paper.b};
  const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  if (dd == 0) return -1;
  const double a = (q[0] * d[0] + q[1] * d[1] + q[2] * d[2]) / dd;
  double off = 0;  // distance from the paper-ink line, in channel units
  for (int k = 0; k < 3; ++k) off = std::max(off, std::abs(q[k] - a * d[k]));
  return off > 40.0 ? -1.0 : std::clamp(a, 0.0, 1.0);
}

double max_alpha_near(const Image& img, double x, double y, Rgba ink, Rgba paper, int radius) {
  const int cx = static_cast<int>(std::floor(x)), cy = static_cast<int>(std::floor(y));
  double best = -1;
  for (int yy = cy - radius; yy <= cy + radius; ++yy)
    for (int xx = cx - radius; xx <= cx + radius; ++xx)
      if (xx >= 0 && yy >= 0 && xx < img.width && yy < img.height) best = std::max(best, blend_alpha(img.at(xx, yy), ink, paper));
  return best;
}

}  // namespace hstsim::render::test
