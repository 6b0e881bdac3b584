#pragma once
// trace.csv: a header row, then one row per output sample. Numbers are written in the shortest
// form that reads back to the same double, so two traces are equal as text exactly when the runs
// were bit-identical.

#include <cstdio>
#include <string>

#include "engine/core/simulation.hpp"

namespace hstsim::codec {

/// How many xi columns a trace of a run with this controller has: one per coefficient of the
/// failure compensation (the constant and each basis signal), none without it.
int trace_xi_columns(const ControllerSpec& controller);
/// The header line (without newline) of a trace with `n_xi` xi columns.
std::string trace_csv_header(int n_xi);
/// Appends one row (with its newline).
void append_trace_csv_row(std::string& out, const Sample& s, int n_xi);

/// A trace written to a file as the run goes.
class TraceCsvFile {
 public:
  /// Creates `path` and writes the header; throws std::runtime_error naming the file on failure.
  TraceCsvFile(const std::string& path, int n_xi);
  ~TraceCsvFile();
  TraceCsvFile(const TraceCsvFile&) = delete;
  TraceCsvFile& operator=(const TraceCsvFile&) = delete;

  void write(const Sample& s);
  /// Flushes and closes; throws std::runtime_error if any write failed (a full disk, say).
  void close();

 private:
  void put(const std::string& text);

  std::string path_;
  std::FILE* f_ = nullptr;
  int error_ = 0;  // errno of the first failed write
  int n_xi_;
  std::string line_;
};

}  // namespace hstsim::codec
