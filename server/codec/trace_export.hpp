#pragma once
// Exact trace exports: a stretch of a run regenerated headless from its scenario (for the live
// server, the session export: the scenario and every command applied), row by row as
// `hstsim run` writes them, at the resolution asked for. A replay is bit for bit the run, so an
// export of any length is what happened, never a summary of it.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/runtime/headless_run.hpp"

namespace hstsim::codec {

struct TraceExportRequest {
  double from = 0.0;              // s, first row at or after it
  double to = kInf;               // s, last row at or before it (and the replay stops there)
  std::uint64_t every_steps = 0;  // 0: the scenario's output grid; N: every N-th step of dt
  std::size_t max_rows = 1'000'000;
};

/// The rows an export of `scenario` over [from, min(to, duration)] would have at most; the
/// request is refused before any work when this exceeds max_rows.
double export_row_bound(const Scenario& scenario, const TraceExportRequest& request);

/// Replays `scenario` to min(request.to, its end) and hands over the rows within [from, to].
/// Throws Refusal naming the parameter when the range has more than max_rows rows (checked
/// before the replay), ExportCancelled when `cancel` becomes true (checked every row).
class ExportCancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "export cancelled"; }
};
runtime::HeadlessRun replay_trace(const Scenario& scenario, const TraceExportRequest& request,
                                  const std::function<void(const LightSample&)>& on_row,
                                  const std::atomic<bool>* cancel = nullptr);

/// The replay as trace.csv text (header and rows; the format of trace_csv.hpp).
std::string replay_trace_csv(const Scenario& scenario, const TraceExportRequest& request,
                             const std::atomic<bool>* cancel = nullptr);

}  // namespace hstsim::codec
