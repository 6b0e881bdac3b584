#pragma once
// metrics.json of `hstsim run`: the run's figures of merit, its status and the scheduled commands
// it refused.

#include <nlohmann/json.hpp>

#include "engine/core/scenario.hpp"
#include "engine/runtime/headless_run.hpp"

namespace hstsim::codec {

/// The report of `run` of `scenario`, which took `wall_s` seconds of wall time.
/// The figures of merit of metrics.json (max_abs_e ... saturated_s_per_motor), also the live
/// metrics of a compared run in GET /api/state.
nlohmann::json metrics_to_json(const RunMetrics& m);
nlohmann::json run_report_to_json(const Scenario& scenario, const runtime::HeadlessRun& run, double wall_s);

}  // namespace hstsim::codec
