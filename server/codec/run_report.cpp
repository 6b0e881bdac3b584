#include "server/codec/run_report.hpp"

#include "server/codec/run_status.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::codec {

nlohmann::json metrics_to_json(const RunMetrics& m) {
  return {
      {"max_abs_e", m.max_abs_e},
      {"rms_e", m.rms_e},
      {"max_abs_e_after_100s", m.max_abs_e_after_100s},
      {"final_abs_e", m.final_abs_e},
      {"max_abs_ev", m.max_abs_ev},
      {"max_abs_F", m.max_abs_F},
      {"chattering_hz", m.chattering_hz},
      {"steps", m.steps},
      {"sim_time", m.sim_time},
      {"saturated_s", m.saturated_s},
      {"saturated_s_per_motor", m.saturated_s_per_motor},
  };
}

nlohmann::json run_report_to_json(const Scenario& scenario, const runtime::HeadlessRun& run, double wall_s) {
  const RunMetrics& m = run.metrics;
  nlohmann::json j = {
      {"scenario", scenario.name},
      {"controller", controller_kind_name(scenario.controller.kind)},
      {"status", run_status_name(run.status.state)},
      {"wall_s", wall_s},
      {"steps_per_second", wall_s > 0 ? m.steps / wall_s : 0.0},
  };
  j.update(metrics_to_json(m));
  j["refused_commands"] = nlohmann::json::array();
  for (const runtime::RunnerEvent& e : run.refused) j["refused_commands"].push_back({{"t", e.t}, {"message", e.text}});
  if (run.status.state == RunState::diverged) {
    j["diverged_at"] = run.status.t;
    j["reason"] = run.status.reason;
  }
  return j;
}

}  // namespace hstsim::codec
