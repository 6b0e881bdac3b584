#include "server/codec/trace_export.hpp"

#include <algorithm>
#include <cmath>

#include "server/codec/json_reader.hpp"
#include "server/codec/trace_csv.hpp"

namespace hstsim::codec {

double export_row_bound(const Scenario& sc, const TraceExportRequest& r) {
  const double to = std::min(r.to, sc.duration), from = std::max(r.from, 0.0);
  if (to < from) return 0.0;
  const double spacing = r.every_steps ? static_cast<double>(r.every_steps) * sc.dt : sc.output_every;
  // Grid points in [from, to] (within the engine's tolerance of an instant at either end).
  return std::floor(to / spacing + 1e-9) - std::ceil(from / spacing - 1e-9) + 1.0;
}

runtime::HeadlessRun replay_trace(const Scenario& sc, const TraceExportRequest& r,
                                  const std::function<void(const LightSample&)>& on_row,
                                  const std::atomic<bool>* cancel) {
  const double bound = export_row_bound(sc, r);
  if (bound > static_cast<double>(r.max_rows))
    throw Refusal(r.every_steps ? "every_steps" : "max_points",
                  "the range has about " + std::to_string(static_cast<long long>(bound)) +
                      " rows at this resolution, more than " + std::to_string(r.max_rows) +
                      "; ask for a shorter range or a coarser every_steps (an export is never thinned)");
  std::size_t rows = 0;
  return runtime::run_headless_rows(
      sc,
      [&](const LightSample& row, const Simulation&) {
        if (cancel && cancel->load(std::memory_order_relaxed)) throw ExportCancelled();
        const double t = row.c[LightSample::t];
        if (t < r.from || t > r.to) return;
        if (++rows > r.max_rows)  // in case the bound above was off by a rounding
          throw Refusal("max_points", "more than " + std::to_string(r.max_rows) + " rows");
        on_row(row);
      },
      {r.every_steps, r.to});
}

std::string replay_trace_csv(const Scenario& sc, const TraceExportRequest& r, const std::atomic<bool>* cancel) {
  const TraceShape shape = trace_shape(sc.controller);
  std::string out = trace_csv_header(shape) + "\n";
  replay_trace(sc, r, [&](const LightSample& row) { append_trace_csv_row(out, row, shape); }, cancel);
  return out;
}

}  // namespace hstsim::codec
