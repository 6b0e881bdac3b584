#include "server/codec/trace_csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace hstsim::codec {

namespace {

/// Appends v in the shortest round-trip form ("nan" for NaN).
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

int trace_xi_columns(const ControllerSpec& c) {
  return c.failure_compensation ? static_cast<int>(c.basis.size()) + 1 : 0;
}

std::string trace_csv_header(int n_xi) {
  std::string h = "t,x,v,xm,vm,e,ev,F,nu0,z2,am,mode,healthy,healthy_est,rho_h,rho_true,lambda_h,V2,dbar";
  for (int k = 0; k < n_xi; ++k) h += ",xi" + std::to_string(k);
  return h;
}

void append_trace_csv_row(std::string& out, const Sample& s, int n_xi) {
  // Time on the output grid, printed short: 0.3 rather than 0.30000000000000004.
  char tb[32];
  auto res = std::to_chars(tb, tb + sizeof tb, s.p.t, std::chars_format::general, 12);
  out.append(tb, res.ptr);
  for (double v : {s.p.x, s.p.v, s.p.xm, s.p.vm, s.p.e, s.p.ev, s.p.F, s.p.nu0, s.p.z2, s.am}) {
    out += ',';
    append_number(out, v);
  }
  out += ',';
  out += std::to_string(s.mode + 1);
  for (double v : {s.healthy_true, s.healthy_est, s.est.rho, s.rho_true, s.lambda, s.v2, s.dbar}) {
    out += ',';
    append_number(out, v);
  }
  for (int k = 0; k < n_xi; ++k) {
    out += ',';
    append_number(out, k < static_cast<int>(s.xi.size()) ? s.xi[k] : 0.0);
  }
  out += '\n';
}

TraceCsvFile::TraceCsvFile(const std::string& path, int n_xi) : path_(path), n_xi_(n_xi) {
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  put(trace_csv_header(n_xi) + "\n");
}

void TraceCsvFile::put(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size() && !error_) error_ = errno;
}

TraceCsvFile::~TraceCsvFile() {
  if (f_) std::fclose(f_);
}

void TraceCsvFile::write(const Sample& s) {
  line_.clear();
  append_trace_csv_row(line_, s, n_xi_);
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
