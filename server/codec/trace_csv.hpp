#pragma once
// The one trace CSV: `hstsim run`'s trace.csv and GET /api/trace?format=csv. A header row of the
// LightSample channel names a run fills (t,x,v,xm,vm,e,ev,F,nu0 first, its xi coefficients, then
// a plugin law's diagnostic channels diag_<name>: TraceShape), then one row per sample. Numbers are written in the shortest form that reads back to the same
// double (time with 12 significant digits: 0.3 rather than 0.30000000000000004), so two traces
// are equal as text exactly when the runs were bit-identical.

#include <cstdio>
#include <string>

#include "engine/core/simulation.hpp"
#include "engine/core/trace_shape.hpp"
#include "engine/runtime/history_store.hpp"

namespace hstsim::codec {

/// The header line (without newline) of a trace with these columns (trace_shape()).
std::string trace_csv_header(const TraceShape& shape);
/// Appends one row (with its newline).
void append_trace_csv_row(std::string& out, const LightSample& s, const TraceShape& shape);
/// The header, then a row per point of `h` (raw samples or min/max envelope pairs).
std::string history_to_csv(const runtime::HistoryColumns& h);

/// A trace written to a file as the run goes.
class TraceCsvFile {
 public:
  /// Creates `path` and writes the header; throws std::runtime_error naming the file on failure.
  TraceCsvFile(const std::string& path, const TraceShape& shape);
  ~TraceCsvFile();
  TraceCsvFile(const TraceCsvFile&) = delete;
  TraceCsvFile& operator=(const TraceCsvFile&) = delete;

  void write(const LightSample& s);
  /// Flushes and closes; throws std::runtime_error if any write failed (a full disk, say).
  void close();

 private:
  void put(const std::string& text);

  std::string path_;
  std::FILE* f_ = nullptr;
  int error_ = 0;  // errno of the first failed write
  TraceShape shape_;
  std::string line_;
};

}  // namespace hstsim::codec
