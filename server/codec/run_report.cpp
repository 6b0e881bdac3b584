#include "server/codec/run_report.hpp"

#include "server/codec/run_status.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::codec {

namespace {

nlohmann::json stations_to_json(const std::vector<StationMetrics>& stations) {
  nlohmann::json list = nlohmann::json::array();
  for (const StationMetrics& s : stations)
    list.push_back({{"position", s.position},
                    {"arrival", s.arrival},
                    {"reference_arrival", s.reference_arrival},
                    {"delay", s.delay},
                    {"stop_error", s.stop_error},
                    {"dwell", s.dwell}});
  return list;
}

}  // namespace

nlohmann::json metrics_to_json(const RunMetrics& m) {
  // NaN (no line, a stop not made) is written as null.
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
      {"traction_energy_kwh", m.traction_energy_kwh},
      {"braking_energy_kwh", m.braking_energy_kwh},
      {"energy_drawn_kwh", m.energy_drawn_kwh},
      {"energy_returned_kwh", m.energy_returned_kwh},
      {"energy_net_kwh", m.energy_net_kwh},
      {"distance_km", m.distance_km},
      {"energy_net_kwh_per_km", m.energy_net_kwh_per_km},
      {"max_abs_jerk", m.max_abs_jerk},
      {"rms_jerk", m.rms_jerk},
      {"jerk_above_comfort_s", m.jerk_above_comfort_s},
      {"stations", stations_to_json(m.stations)},
      {"worst_delay_s", m.worst_delay_s},
      {"worst_stop_error_m", m.worst_stop_error_m},
      {"stations_missed", m.stations_missed},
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
