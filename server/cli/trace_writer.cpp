#include "server/cli/trace_writer.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace hstsim::cli {

void append_number(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

std::string TraceWriter::header(int n_xi) {
  std::string h = "t,x,v,xm,vm,e,ev,F,nu0,z2,am,mode,healthy,healthy_est,rho_h,rho_true,lambda_h,V2,dbar";
  for (int k = 0; k < n_xi; ++k) h += ",xi" + std::to_string(k);
  return h;
}

TraceWriter::TraceWriter(const std::string& path, int, int n_xi) : n_xi_(n_xi) {
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) throw std::runtime_error("cannot write " + path);
  const std::string h = header(n_xi) + "\n";
  std::fwrite(h.data(), 1, h.size(), f_);
}

TraceWriter::~TraceWriter() {
  if (f_) std::fclose(f_);
}

void TraceWriter::write(const Sample& s) {
  line_.clear();
  // Time on the output grid, printed short: 0.3 rather than 0.30000000000000004.
  char tb[32];
  auto res = std::to_chars(tb, tb + sizeof tb, s.p.t, std::chars_format::general, 12);
  line_.append(tb, res.ptr);
  for (double v : {s.p.x, s.p.v, s.p.xm, s.p.vm, s.p.e, s.p.ev, s.p.F, s.p.nu0, s.p.z2, s.am}) {
    line_ += ',';
    append_number(line_, v);
  }
  line_ += ',';
  line_ += std::to_string(s.mode + 1);
  for (double v : {s.healthy_true, s.healthy_est, s.est.rho, s.rho_true, s.lambda, s.v2, s.dbar}) {
    line_ += ',';
    append_number(line_, v);
  }
  for (int k = 0; k < n_xi_; ++k) {
    line_ += ',';
    append_number(line_, k < static_cast<int>(s.xi.size()) ? s.xi[k] : 0.0);
  }
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), f_);
}

}  // namespace hstsim::cli
