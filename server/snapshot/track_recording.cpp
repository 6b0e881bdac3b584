#include "server/snapshot/track_recording.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "engine/core/trace_shape.hpp"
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
      runs_[k].track.name = info.name(k);
      const std::size_t steps = static_cast<std::size_t>((to - from) / sc.dt) + 16;
      runs_[k].track.reserve(steps, which_[k]);
      for (const std::string& name : trace_shape(sc.controller).diagnostics) {
        runs_[k].track.diagnostics.push_back({name, {}});
        runs_[k].track.diagnostics.back().v.reserve(steps);
      }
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
    if (sim.done() || sim.time() >= to_) end(sim, k);
  }
  void on_round(runtime::SessionStepper&, std::size_t) override {}
  void on_command(runtime::SessionStepper&, const ScheduledCommand&) override {}

  /// Whether some run has yet to reach the window's end.
  bool going() const {
    return std::any_of(runs_.begin(), runs_.end(), [](const Run& r) { return !r.ended; });
  }

  SessionRecording take() {
    SessionRecording out;
    out.track.intervals = std::move(intervals_);
    for (Run& r : runs_) {
      out.track.runs.push_back(std::move(r.track));
      out.status.push_back(r.status);
    }
    return out;
  }

 private:
  struct Run {
    render::RunTrack track;
    SimStatus status;
    double keep_from = 0.0;
    bool ended = false;
  };

  /// The run's divergence, and for run 0 (the display's) the modes and faults (scheduled ones
  /// too), as they stand at the window's end.
  void end(const Simulation& sim, std::size_t k) {
    Run& run = runs_[k];
    run.ended = true;
    run.status = sim.status();
    if (run.status.state == RunState::diverged) run.track.diverged_at = run.status.t;
    if (k != 0) return;
    intervals_ = render::scenario_intervals(sim.scenario(), sim.faults(), sim.scenario().duration, run.track.t, run.track.x);
    if (run.status.state == RunState::diverged)
      intervals_.push_back({render::Interval::Kind::fault, run.status.t, run.status.t, "diverged"});
  }

  void keep(const Simulation& sim, std::size_t k) {
    const render::TrackColumnSet& which = which_[k];
    render::RunTrack& c = runs_[k].track;
    // The healthy panel needs the estimates, which cost a pass over the adaptive state per step;
    // a plugin law's diagnostic channels are asked for in the same sample.
    if (which.health || !c.diagnostics.empty()) {
      sim.light_sample(light_);
      c.append(sim.point(), which, light_.c[LightSample::healthy], light_.c[LightSample::healthy_est]);
      for (std::size_t i = 0; i < c.diagnostics.size(); ++i)
        c.diagnostics[i].v.push_back(light_.c[LightSample::diag0 + static_cast<int>(i)]);
    } else {
      c.append(sim.point(), which);
    }
  }

  std::vector<render::TrackColumnSet> which_;
  double to_;
  std::vector<Run> runs_;
  std::vector<render::Interval> intervals_;
  LightSample light_;  // reused: light_sample() does not allocate, unlike sample()
};

bool draws_every_run(render::TrackPanel p) {
  return p == render::TrackPanel::error || p == render::TrackPanel::speed_error || p == render::TrackPanel::force;
}

}  // namespace

SessionRecording record_session(const std::vector<runtime::CompareRun>& runs, const std::vector<render::TrackPanel>& panels,
                                double from, double to) {
  if (runs.empty()) throw std::invalid_argument("a session needs at least one run");
  const Scenario& first = runs.front().scenario;
  render::TrackColumnSet which0 = render::track_panel_columns(panels);
  which0.x = which0.x || render::needs_positions(first);  // mode bands and the line follow the train
  std::vector<render::TrackColumnSet> which{which0};
  // The others draw only in the panels that draw every run: record nothing else of them.
  std::vector<render::TrackPanel> drawn;
  std::copy_if(panels.begin(), panels.end(), std::back_inserter(drawn), draws_every_run);
  runtime::LoadScenario load{first, {}};
  if (!drawn.empty() && runs.size() > 1) {
    load.compare = runs;
    which.resize(runs.size(), render::track_panel_columns(drawn));
  }

  const auto info = runtime::describe_session(std::move(load), 1);
  WindowRecorder recorder(std::move(which), from, to, *info);
  runtime::SessionStepper stepper(info, &recorder);
  while (recorder.going()) stepper.step_round();
  SessionRecording out = recorder.take();
  // A single run keeps the name it was given (the session calls it "").
  out.track.runs.front().name = runs.front().name;
  if (first.line) out.track.profile = render::line_profile(*first.line);
  out.track.title = first.name;
  if (!first.description.empty()) out.track.title += " — " + first.description;
  return out;
}

}  // namespace hstsim::snapshot
