#include "server/snapshot/track_recording.hpp"

#include <algorithm>
#include <stdexcept>

#include "engine/runtime/session_stepper.hpp"

namespace hstsim::snapshot {

namespace {

/// Keeps each run's steps in the window, stepped as a live session's runs are (in lockstep), and
/// takes each run's status and faults when it first stands at or past the window's end: from
/// there on, what the lockstep steps it further (to keep up with a run a step ahead) is not the
/// recording's, so that each run's recording is what the run has by itself.
class WindowRecorder final : public runtime::StepObserver {
 public:
  WindowRecorder(std::vector<render::TrackColumnSet> which, double from, double to, const runtime::SessionInfo& info)
      : which_(std::move(which)), to_(to), runs_(which_.size()) {
    for (std::size_t k = 0; k < runs_.size(); ++k) {
      const Scenario& sc = info.run_scenario(k);
      // Steps are at most dt apart, so this keeps the last step before the window as well: the
      // curve reaches the left edge.
      runs_[k].keep_from = from - sc.dt * (1.0 + 1e-9);
      runs_[k].rec.columns.reserve(static_cast<std::size_t>((to - from) / sc.dt) + 16, which_[k]);
    }
  }

  void on_start(runtime::SessionStepper& s) override {
    for (std::size_t k = 0; k < runs_.size(); ++k) on_point(s, k);
  }
  void on_point(runtime::SessionStepper& s, std::size_t k) override {
    Run& run = runs_[k];
    if (run.ended) return;
    const Simulation& sim = s.sim(k);
    if (sim.time() >= run.keep_from) keep(sim, k);
    if (sim.done() || sim.time() >= to_) end(sim, run);
  }
  void on_round(runtime::SessionStepper&, std::size_t) override {}
  void on_command(runtime::SessionStepper&, const ScheduledCommand&) override {}

  /// Whether some run has yet to reach the window's end.
  bool going() const {
    return std::any_of(runs_.begin(), runs_.end(), [](const Run& r) { return !r.ended; });
  }

  TrackRecording take(std::size_t k) { return std::move(runs_[k].rec); }

 private:
  struct Run {
    TrackRecording rec;
    double keep_from = 0.0;
    bool ended = false;
  };

  /// The run's modes, faults (scheduled ones too) and divergence, as they stand at the window's end.
  static void end(const Simulation& sim, Run& run) {
    run.ended = true;
    run.rec.status = sim.status();
    render::TrackColumns& c = run.rec.columns;
    c.intervals = render::scenario_intervals(sim.scenario(), sim.faults(), sim.scenario().duration, c.t, c.x);
    if (run.rec.status.state == RunState::diverged)
      c.intervals.push_back({render::Interval::Kind::fault, run.rec.status.t, run.rec.status.t, "diverged"});
  }

  void keep(const Simulation& sim, std::size_t k) {
    const render::TrackColumnSet& which = which_[k];
    render::TrackColumns& c = runs_[k].rec.columns;
    // The healthy panel needs the estimates, which cost a pass over the adaptive state per step.
    if (which.health) {
      sim.light_sample(light_);
      c.append(sim.point(), which, light_.c[LightSample::healthy], light_.c[LightSample::healthy_est]);
    } else {
      c.append(sim.point(), which);
    }
  }

  std::vector<render::TrackColumnSet> which_;
  double to_;
  std::vector<Run> runs_;
  LightSample light_;  // reused: light_sample() does not allocate, unlike sample()
};

/// The session's runs recorded over [from, to], run k keeping the columns which[k].
std::vector<TrackRecording> record_session(runtime::LoadScenario load, std::vector<render::TrackColumnSet> which, double from,
                                           double to) {
  const auto info = runtime::describe_session(std::move(load), 1);
  WindowRecorder recorder(std::move(which), from, to, *info);
  runtime::SessionStepper stepper(info, &recorder);
  while (recorder.going()) stepper.step_round();
  std::vector<TrackRecording> out;
  for (std::size_t k = 0; k < info->size(); ++k) out.push_back(recorder.take(k));
  return out;
}

render::TrackColumnSet primary_columns(const Scenario& scenario, const std::vector<render::TrackPanel>& panels) {
  render::TrackColumnSet which = render::track_panel_columns(panels);
  which.x = which.x || render::needs_positions(scenario);  // mode bands and the line follow the train
  return which;
}

void title(render::TrackColumns& c, const Scenario& scenario) {
  if (scenario.line) c.profile = render::line_profile(*scenario.line);
  c.title = scenario.name;
  if (!scenario.description.empty()) c.title += " — " + scenario.description;
}

}  // namespace

TrackRecording record_track(const Scenario& scenario, const std::vector<render::TrackPanel>& panels, double from, double to) {
  TrackRecording r = std::move(record_session({scenario, {}}, {primary_columns(scenario, panels)}, from, to).front());
  title(r.columns, scenario);
  return r;
}

ComparisonRecording record_comparison(const std::vector<runtime::CompareRun>& runs, const std::vector<render::TrackPanel>& panels,
                                      double from, double to) {
  if (runs.empty()) throw std::invalid_argument("a comparison needs at least one run");
  // The others draw only in these panels: record nothing else of them.
  std::vector<render::TrackPanel> drawn;
  for (render::TrackPanel p : panels)
    if (p == render::TrackPanel::error || p == render::TrackPanel::speed_error || p == render::TrackPanel::force)
      drawn.push_back(p);
  const Scenario& first = runs.front().scenario;
  std::vector<render::TrackColumnSet> which{primary_columns(first, panels)};
  runtime::LoadScenario load{first, {}};
  if (!drawn.empty() && runs.size() > 1) {
    load.compare = runs;
    which.resize(runs.size(), render::track_panel_columns(drawn));
  }
  std::vector<TrackRecording> recorded = record_session(std::move(load), std::move(which), from, to);

  ComparisonRecording out;
  out.primary = std::move(recorded.front());
  render::TrackColumns& c = out.primary.columns;
  title(c, first);
  c.run_name = runs.front().name;
  if (out.primary.status.state == RunState::diverged) c.run_diverged_at = out.primary.status.t;
  out.status.push_back(out.primary.status);
  for (std::size_t k = 1; k < recorded.size(); ++k) {
    TrackRecording& r = recorded[k];
    render::ComparedTrack& track = c.compared.emplace_back();
    track.name = runs[k].name;
    track.t = std::move(r.columns.t);
    track.e = std::move(r.columns.e);
    track.ev = std::move(r.columns.ev);
    track.F = std::move(r.columns.F);
    if (r.status.state == RunState::diverged) track.diverged_at = r.status.t;
    out.status.push_back(r.status);
  }
  return out;
}

}  // namespace hstsim::snapshot
