#include "server/codec/trace_csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace hstsim::codec {

namespace {

/// Appends v in the shortest round-trip form ("nan", "inf", "-inf" where not finite).
void append_number(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

}  // namespace

std::string trace_csv_header(const TraceShape& shape) {
  std::string h;
  for (int k = 0; k < shape.columns(); ++k) {
    if (k) h += ',';
    h += shape.name(k);
  }
  return h;
}

void append_trace_csv_row(std::string& out, const LightSample& s, const TraceShape& shape) {
  // Time on the output grid, printed short: 0.3 rather than 0.30000000000000004.
  char tb[32];
  auto res = std::to_chars(tb, tb + sizeof tb, s.c[LightSample::t], std::chars_format::general, 12);
  out.append(tb, res.ptr);
  for (int k = 1; k < shape.columns(); ++k) {
    out += ',';
    append_number(out, s.c[shape.channel(k)]);
  }
  out += '\n';
}

std::string history_to_csv(const runtime::HistoryColumns& h) {
  std::string out = trace_csv_header(h.xi) + "\n";
  LightSample row;
  for (std::size_t i = 0; i < h.size(); ++i) {
    for (int k = 0; k < LightSample::channels(h.xi); ++k) row.c[k] = h.c[k][i];
    append_trace_csv_row(out, row, h.xi);
  }
  return out;
}

TraceCsvFile::TraceCsvFile(const std::string& path, const TraceShape& shape) : path_(path), shape_(shape) {
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  put(trace_csv_header(shape_) + "\n");
}

void TraceCsvFile::put(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size() && !error_) error_ = errno;
}

TraceCsvFile::~TraceCsvFile() {
  if (f_) std::fclose(f_);
}

void TraceCsvFile::write(const LightSample& s) {
  line_.clear();
  append_trace_csv_row(line_, s, shape_);
  put(line_);
}

void TraceCsvFile::close() {
  if (!f_) return;
  if (std::fflush(f_) != 0 && !error_) error_ = errno;
  if (std::fclose(f_) != 0 && !error_) error_ = errno;
  f_ = nullptr;
  if (error_) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(error_));
}

}  // namespace hstsim::codec
