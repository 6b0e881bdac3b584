#pragma once
// A reader of the compact /ws frames for tests, written from the layout in server/INTERFACES.md
// ("Compact encoding"), not from the server's writer: magic, header length, JSON header, then
// the columns, each aligned to its element size. Throws std::runtime_error on anything else.

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hstsim::testing_columns {

struct Frame {
  nlohmann::json header;                             // without the columns
  std::map<std::string, std::vector<double>> cols;   // every value widened to double
  std::map<std::string, std::string> types;          // "f64" or "f32"
  std::map<std::string, std::size_t> offsets;        // byte offset of each column in the frame
};

inline Frame read_frame(const std::string& b) {
  if (b.size() < 8 || b.compare(0, 4, "HSC1") != 0) throw std::runtime_error("no HSC1 magic");
  const auto u = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(b[i])); };
  const std::uint32_t len = u(4) | u(5) << 8 | u(6) << 16 | u(7) << 24;
  if (8 + std::size_t{len} > b.size()) throw std::runtime_error("header beyond the frame");
  if ((8 + len) % 8 != 0) throw std::runtime_error("header not padded to 8 bytes");
  Frame f;
  f.header = nlohmann::json::parse(b.substr(8, len));
  const std::size_t n = f.header.at("points").get<std::size_t>();
  std::size_t at = 8 + len;
  for (const auto& spec : f.header.at("columns")) {
    const std::string s = spec.get<std::string>();
    const std::string name = s.substr(0, s.find(':')), type = s.substr(s.find(':') + 1);
    const std::size_t size = type == "f64" ? 8 : type == "f32" ? 4 : 0;
    if (size == 0) throw std::runtime_error("unknown column type " + type);
    if (at % size != 0) throw std::runtime_error("column " + name + " misaligned");
    if (at + n * size > b.size()) throw std::runtime_error("column " + name + " beyond the frame");
    std::vector<double>& col = f.cols[name];
    for (std::size_t i = 0; i < n; ++i) {
      std::uint8_t raw[8];
      for (std::size_t k = 0; k < size; ++k) raw[k] = static_cast<std::uint8_t>(b[at + i * size + k]);  // little-endian host
      if (size == 8) {
        double v;
        std::memcpy(&v, raw, 8);
        col.push_back(v);
      } else {
        float v;
        std::memcpy(&v, raw, 4);
        col.push_back(v);
      }
    }
    f.types[name] = type;
    f.offsets[name] = at;
    at += n * size;
  }
  if (at != b.size()) throw std::runtime_error("bytes after the last column");
  f.header.erase("columns");
  return f;
}

}  // namespace hstsim::testing_columns
