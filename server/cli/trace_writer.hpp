#pragma once
// trace.csv: one row per output sample, header first. Numbers are written in the shortest form
// that reads back to the same double, so two traces are equal as text exactly when the runs
// were bit-identical.

#include <cstdio>
#include <string>

#include "engine/core/simulation.hpp"

namespace hstsim::cli {

class TraceWriter {
 public:
  /// Opens `path` for writing; throws std::runtime_error on failure.
  TraceWriter(const std::string& path, int motors, int n_xi);
  ~TraceWriter();
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  void write(const Sample& s);
  /// The header line, without newline.
  static std::string header(int n_xi);

 private:
  std::FILE* f_ = nullptr;
  int n_xi_;
  std::string line_;
};

/// Appends v in the shortest round-trip form ("nan" for NaN).
void append_number(std::string& out, double v);

}  // namespace hstsim::cli
