#include "server/codec/columns_frame.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "server/codec/api_codec.hpp"
#include "server/codec/history_fields.hpp"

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

std::string columns_frame(nlohmann::ordered_json header, const std::vector<FrameRun>& runs, std::size_t count) {
  struct Column {
    const std::vector<double>* values;
    std::size_t first;
    bool f64;
  };
  std::vector<Column> order;  // float64 columns first (alignment), then float32
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (int pass = 0; pass < 2; ++pass)
    for (const FrameRun& r : runs)
      for (int k = 0; k < LightSample::channels(r.columns->xi); ++k)
        if (channel_is_f64(k) == (pass == 0)) {
          order.push_back({&r.columns->c[k], r.first, pass == 0});
          names.push_back(std::to_string(r.index) + "." + LightSample::name(k) + (pass == 0 ? ":f64" : ":f32"));
        }
  header["points"] = count;
  header["columns"] = std::move(names);
  std::string head = header.dump();
  head.append((8 - head.size() % 8) % 8, ' ');

  std::size_t bytes = 8 + head.size();
  for (const Column& c : order) bytes += count * (c.f64 ? 8 : 4);
  std::string out;
  out.reserve(bytes);
  out.append(kColumnsMagic, 4);
  const auto length = static_cast<std::uint32_t>(head.size());
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((length >> (8 * i)) & 0xff));
  out += head;
  for (const Column& c : order) {
    if (c.f64) append_column<double>(out, *c.values, c.first, count);
    else append_column<float>(out, *c.values, c.first, count);
  }
  return out;
}

std::string batch_to_binary(const SamplesMessage& m) {
  // The JSON encoding's field order, so that a reader can find seq and wall in the first bytes.
  nlohmann::ordered_json header = {{"type", "samples"}, {"seq", m.seq}, {"skipped", m.skipped}, {"wall", m.wall_ms},
                                   {"epoch", m.epoch}};
  header["state"] = nlohmann::ordered_json::parse(m.state.dump());
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  std::vector<FrameRun> frame_runs;
  for (std::size_t k = 0; k < m.runs.size(); ++k) {
    runs.push_back(nlohmann::ordered_json::parse(m.runs[k].dump()));
    frame_runs.push_back({k, &m.columns[k], 0});
  }
  header["runs"] = std::move(runs);
  // Every run has a row at each of the batch's times (NaN once it ended), or none of them has.
  return columns_frame(std::move(header), frame_runs, m.columns.empty() ? 0 : m.columns.front().size());
}

std::vector<std::shared_ptr<const std::string>> history_parts(const runtime::SessionHistories& h, std::size_t points_per_part) {
  const std::size_t per = std::max<std::size_t>(points_per_part, 1);
  auto parts_of = [per](const runtime::HistoryColumns& c) { return std::max<std::size_t>((c.size() + per - 1) / per, 1); };
  std::size_t parts = 0;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const runtime::RunHistory& r : h.runs) {
    parts += parts_of(r.columns);
    nlohmann::ordered_json run = nlohmann::ordered_json::object();
    visit_run_history_fields(r, [&run](const char* key, const auto& value) { run[key] = value; });
    runs.push_back(std::move(run));
  }
  const std::uint64_t epoch = h.session ? h.session->epoch : 0;
  std::vector<std::shared_ptr<const std::string>> out;
  out.reserve(parts);
  for (std::size_t k = 0; k < h.runs.size(); ++k) {
    const runtime::HistoryColumns& c = h.runs[k].columns;
    const std::size_t n = c.size();
    for (std::size_t p = 0; p < parts_of(c); ++p) {
      const std::size_t first = p * per, count = std::min(per, n - std::min(n, first));
      nlohmann::ordered_json header = {{"type", "history"}, {"epoch", epoch}, {"runs", runs}, {"part", out.size()}, {"parts", parts}};
      out.push_back(std::make_shared<const std::string>(columns_frame(std::move(header), {{k, &c, first}}, count)));
    }
  }
  return out;
}

}  // namespace hstsim::codec
