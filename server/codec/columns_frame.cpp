#include "server/codec/columns_frame.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "server/codec/api_codec.hpp"

namespace hstsim::codec {

static_assert(std::endian::native == std::endian::little, "the compact encoding writes the host's bytes as little-endian");

bool channel_is_f64(int k) { return k == LightSample::t || k == LightSample::x || k == LightSample::xm; }

namespace {

template <class T>
void append_column(std::string& out, const std::vector<double>& col, std::size_t first, std::size_t count) {
  const std::size_t at = out.size();
  out.resize(at + count * sizeof(T));
  char* p = out.data() + at;
  for (std::size_t i = 0; i < count; ++i, p += sizeof(T)) {
    const T v = static_cast<T>(col[first + i]);
    std::memcpy(p, &v, sizeof(T));
  }
}

}  // namespace

std::string columns_frame(nlohmann::ordered_json header, const runtime::HistoryColumns& h, std::size_t first, std::size_t count,
                          const ExtraColumns& extra) {
  const int channels = LightSample::channels(h.xi);
  std::vector<int> order;  // float64 columns first (alignment), then float32
  for (int pass = 0; pass < 2; ++pass)
    for (int k = 0; k < channels; ++k)
      if (channel_is_f64(k) == (pass == 0)) order.push_back(k);
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (int k : order) names.push_back(std::string(LightSample::name(k)) + (channel_is_f64(k) ? ":f64" : ":f32"));
  for (const auto& [name, col] : extra) names.push_back(name + ":f32");
  header["points"] = count;
  header["columns"] = std::move(names);
  std::string head = header.dump();
  head.append((8 - head.size() % 8) % 8, ' ');

  std::size_t bytes = 8 + head.size();
  for (int k : order) bytes += count * (channel_is_f64(k) ? 8 : 4);
  bytes += extra.size() * count * 4;
  std::string out;
  out.reserve(bytes);
  out.append(kColumnsMagic, 4);
  const auto length = static_cast<std::uint32_t>(head.size());
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((length >> (8 * i)) & 0xff));
  out += head;
  for (int k : order) {
    if (channel_is_f64(k)) append_column<double>(out, h.c[k], first, count);
    else append_column<float>(out, h.c[k], first, count);
  }
  for (const auto& [name, col] : extra) append_column<float>(out, col, first, count);
  return out;
}

std::string batch_to_binary(const runtime::StreamBatch& b, const runtime::Snapshot& s, double wall_ms) {
  const runtime::HistoryColumns cols = batch_columns(b);
  // The JSON encoding's field order, so that a reader can find seq and wall in the first bytes.
  nlohmann::ordered_json header = {{"type", "samples"}, {"seq", b.seq}, {"skipped", b.skipped}, {"wall", wall_ms}};
  header["state"] = nlohmann::ordered_json::parse(brief_state_json(s).dump());
  ExtraColumns extra;
  if (!b.runs.empty()) {
    header["runs"] = b.run_names;
    for (std::size_t k = 0; k < b.runs.size(); ++k)
      for (int ch : kComparedChannels) {
        std::vector<double> col;
        col.reserve(b.runs[k].size());
        for (const LightSample& x : b.runs[k]) col.push_back(x.c[ch]);
        extra.emplace_back(b.run_names[k] + "." + LightSample::name(ch), std::move(col));
      }
  }
  return columns_frame(std::move(header), cols, 0, cols.size(), extra);
}

std::vector<std::shared_ptr<const std::string>> history_parts(const runtime::HistoryColumns& h, std::size_t points_per_part,
                                                              const std::string& run) {
  const std::size_t n = h.size(), per = std::max<std::size_t>(points_per_part, 1);
  const std::size_t parts = std::max<std::size_t>((n + per - 1) / per, 1);
  std::vector<std::shared_ptr<const std::string>> out;
  out.reserve(parts);
  for (std::size_t p = 0; p < parts; ++p) {
    const std::size_t first = p * per, count = std::min(per, n - std::min(n, first));
    nlohmann::ordered_json header = {{"type", "history"}};
    if (!run.empty()) header["run"] = run;
    header["envelope"] = h.envelope;
    header["resolution"] = h.resolution;
    header["part"] = p;
    header["parts"] = parts;
    out.push_back(std::make_shared<const std::string>(columns_frame(std::move(header), h, first, count)));
  }
  return out;
}

}  // namespace hstsim::codec
