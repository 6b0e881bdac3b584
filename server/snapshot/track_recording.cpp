#include "server/snapshot/track_recording.hpp"

#include <algorithm>
#include <stdexcept>

namespace hstsim::snapshot {

TrackRecording record_track(const Scenario& scenario, const std::vector<render::TrackPanel>& panels, double from, double to) {
  render::TrackColumnSet which = render::track_panel_columns(panels);
  which.x = which.x || render::needs_positions(scenario);  // mode bands and the line follow the train
  Simulation sim(scenario);
  TrackRecording r;
  render::TrackColumns& c = r.columns;
  c.reserve(static_cast<std::size_t>((to - from) / scenario.dt) + 16, which);
  LightSample light;  // reused: light_sample() does not allocate, unlike sample()
  auto keep = [&] {
    // The healthy panel needs the estimates, which cost a pass over the adaptive state per step.
    if (which.health) {
      sim.light_sample(light);
      c.append(sim.point(), which, light.c[LightSample::healthy], light.c[LightSample::healthy_est]);
    } else {
      c.append(sim.point(), which);
    }
  };
  // Steps are at most dt apart, so this keeps the last step before the window as well: the curve
  // reaches the left edge. The loop stops after the first step at or past the window's end.
  const double keep_from = from - scenario.dt * (1.0 + 1e-9);
  if (sim.time() >= keep_from) keep();
  while (!sim.done() && sim.time() < to) {
    sim.step();
    if (sim.time() >= keep_from) keep();
  }
  r.status = sim.status();
  c.intervals = render::scenario_intervals(sim.scenario(), sim.faults(), scenario.duration, c.t, c.x);
  if (r.status.state == RunState::diverged)
    c.intervals.push_back({render::Interval::Kind::fault, r.status.t, r.status.t, "diverged"});
  if (scenario.line) c.profile = render::line_profile(*scenario.line);
  c.title = scenario.name;
  if (!scenario.description.empty()) c.title += " — " + scenario.description;
  return r;
}

ComparisonRecording record_comparison(const std::vector<NamedScenario>& runs, const std::vector<render::TrackPanel>& panels,
                                      double from, double to) {
  if (runs.empty()) throw std::invalid_argument("a comparison needs at least one run");
  ComparisonRecording out;
  out.primary = record_track(runs.front().scenario, panels, from, to);
  out.status.push_back(out.primary.status);
  render::TrackColumns& c = out.primary.columns;
  c.run_name = runs.front().name;
  if (out.primary.status.state == RunState::diverged) c.run_diverged_at = out.primary.status.t;
  // The others draw only in these panels: record nothing else of them.
  std::vector<render::TrackPanel> drawn;
  for (render::TrackPanel p : panels)
    if (p == render::TrackPanel::error || p == render::TrackPanel::speed_error || p == render::TrackPanel::force)
      drawn.push_back(p);
  for (std::size_t i = 1; i < runs.size() && !drawn.empty(); ++i) {
    TrackRecording r = record_track(runs[i].scenario, drawn, from, to);
    render::ComparedTrack track;
    track.name = runs[i].name;
    track.t = std::move(r.columns.t);
    track.e = std::move(r.columns.e);
    track.ev = std::move(r.columns.ev);
    track.F = std::move(r.columns.F);
    if (r.status.state == RunState::diverged) track.diverged_at = r.status.t;
    c.compared.push_back(std::move(track));
    out.status.push_back(r.status);
  }
  return out;
}

}  // namespace hstsim::snapshot
