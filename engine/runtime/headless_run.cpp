#include "engine/runtime/headless_run.hpp"

#include <optional>

#include "engine/core/lyapunov_monitor.hpp"
#include "engine/runtime/session_stepper.hpp"

namespace hstsim::runtime {

namespace {

bool at_visit(const Simulation& sim, const HeadlessOptions& o) {
  if (o.every_steps == 0) return sim.at_output();
  return sim.at_grid() && static_cast<std::uint64_t>(sim.grid_index()) % o.every_steps == 0;
}

/// Hands the caller the output times of the session's one run, and keeps the commands it refused
/// (taken at each output time, so that a long run's other events do not pile up in between).
class OutputVisits final : public StepObserver {
 public:
  OutputVisits(const OutputVisitor& visit, const HeadlessOptions& options, std::vector<RunnerEvent>& refused)
      : visit_(visit), options_(options), refused_(refused) {}

  void on_start(SessionStepper& s) override { on_point(s, 0); }
  void on_point(SessionStepper& s, std::size_t k) override {
    if (!at_visit(s.sim(k), options_)) return;
    visit_(s.sim(k));
    take_refused(s);
  }
  void on_round(SessionStepper&, std::size_t) override {}
  void on_command(SessionStepper&, const ScheduledCommand&) override {}

  void take_refused(SessionStepper& s) {
    events_.clear();
    s.take_events(events_);
    for (RunnerEvent& e : events_)
      if (e.kind == "command_error") refused_.push_back(std::move(e));
  }

 private:
  const OutputVisitor& visit_;
  const HeadlessOptions& options_;
  std::vector<RunnerEvent>& refused_;
  std::vector<RunnerEvent> events_;
};

}  // namespace

HeadlessRun run_headless(const Scenario& scenario, const OutputVisitor& on_output, const HeadlessOptions& options) {
  // The same stepping as a live session of one run, without its clock: what a run reaches here
  // it reaches there, bit for bit.
  HeadlessRun run;
  OutputVisits visits(on_output, options, run.refused);
  SessionStepper stepper(describe_session(LoadScenario{scenario, {}}, 1), &visits);
  while (!stepper.all_done() && stepper.time() < options.until) stepper.step_round();
  visits.take_refused(stepper);
  run.metrics = stepper.metrics(0);
  run.status = stepper.sim(0).status();
  run.end_time = stepper.sim(0).time();
  return run;
}

HeadlessRun run_headless_rows(const Scenario& scenario, const RowVisitor& on_row, const HeadlessOptions& options) {
  LightSample row;  // reused: light_sample() does not allocate
  std::optional<LyapunovMonitor> monitor;  // the V2 column, of the simulation run_headless owns
  return run_headless(
      scenario,
      [&](const Simulation& sim) {
        if (!monitor) monitor.emplace(sim);
        sim.light_sample(row);
        monitor->annotate(row);
        on_row(row, sim);
      },
      options);
}

}  // namespace hstsim::runtime
