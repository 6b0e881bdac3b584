#pragma once
// SessionStepper: the stepping of one live session, runs[0..N) in lockstep. It builds the runs
// of a load, steps them round by round (the first run that goes on steps once, every other one
// until it is as far), fans each command out to the runs that go on, keeps the session log (the
// commands applied since the load or reset, for the export) and turns the engine's events into
// the session's. Single-threaded and clockless: whoever owns it decides when it steps (SimRunner
// paces it against a clock; a test steps it by hand). What the runs reach goes to a StepObserver
// (the recording) as they reach it.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/lyapunov_monitor.hpp"
#include "engine/core/run_metrics.hpp"
#include "engine/core/simulation.hpp"
#include "engine/runtime/event_log.hpp"
#include "engine/runtime/session_info.hpp"

namespace hstsim::runtime {

class SessionStepper;

/// One run of a session as it stands (Snapshot::runs).
struct RunView {
  std::string name;
  ControllerSpec controller;
  SimStatus status;
  Sample sample;         // V2 annotated
  RunMetrics metrics;    // so far, as `hstsim run` computes them over the whole run
  std::uint64_t steps = 0;
};

/// What the runs reach, told on the stepping thread as they reach it.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// The runs stand at their initial points: a load or a reset built them.
  virtual void on_start(SessionStepper& s) = 0;
  /// Run k stands on a new step point.
  virtual void on_point(SessionStepper& s, std::size_t k) = 0;
  /// A lockstep round ended; run `lead` set its time.
  virtual void on_round(SessionStepper& s, std::size_t lead) = 0;
  /// A command took effect at this instant (the points the runs stand on show it) and went into
  /// the session log as `logged`.
  virtual void on_command(SessionStepper& s, const ScheduledCommand& logged) = 0;
};

class SessionStepper {
 public:
  /// The runs of `info`, at their initial points; `observer` (may be null) must outlive this.
  SessionStepper(std::shared_ptr<const SessionInfo> info, StepObserver* observer);
  SessionStepper(const SessionStepper&) = delete;
  SessionStepper& operator=(const SessionStepper&) = delete;

  /// Builds the runs of `info` anew, the log empty.
  void load(std::shared_ptr<const SessionInfo> info);
  /// The same load from its start.
  void reset() { load(info_); }

  const std::shared_ptr<const SessionInfo>& info() const { return info_; }
  std::size_t size() const { return runs_.size(); }
  const Simulation& sim(std::size_t k) const { return *runs_[k].sim; }
  /// Run k's observer of V2 (annotating caches per segment, hence not const).
  LyapunovMonitor& monitor(std::size_t k) const { return *runs_[k].monitor; }
  /// The run whose clock the session follows: the first that has not ended (else run 0).
  std::size_t lead() const;
  /// The session's simulated time: the furthest any run has got.
  double time() const;
  /// Every run has finished or diverged.
  bool all_done() const;

  /// One lockstep round (the session must not be all_done()).
  void step_round();

  /// An engine command for every run that goes on, at this instant: run lead()'s refusal, if any
  /// (nothing changed then); a refusal by another run is that run's command_error event. An
  /// injection without a start (kNow) starts now; `fault_id` gets the id it was given.
  std::optional<Error> apply(Command& c, int& fault_id);
  /// The commands applied since the load or reset, at the time each took effect.
  const std::vector<ScheduledCommand>& log() const { return log_; }

  /// Moves the events since the last take to the end of `out`, in the order they happened:
  /// what all runs share told once, by the first run still going at the time.
  void take_events(std::vector<RunnerEvent>& out);
  /// Run k's metrics so far, over every point it has reached: what `hstsim run` computes over
  /// the whole run, when the run is at its end.
  RunMetrics metrics(std::size_t k) const;
  /// Every run's view with its live metrics, run 0 first: one for a single run, named "".
  std::vector<RunView> run_views() const;

 private:
  struct Run {
    std::unique_ptr<Simulation> sim;
    std::unique_ptr<LyapunovMonitor> monitor;  // of sim (destroyed first: member order)
    MetricsAccumulator metrics;
    /// The length of the step whose end point is not yet in `metrics` (0 for the initial point):
    /// a point is counted when the next step starts, so that a command applied at its instant is
    /// in it, as in a replay, where the schedule applies before the point is measured.
    std::optional<double> unmetered;
  };
  void step(Run& run);
  std::optional<Error> compared_gains(const GainUpdate& update);
  void take_events(std::size_t k, std::vector<RunnerEvent>& out);
  /// Whether run k tells the events all runs share at time t: every run before it had ended then.
  bool tells_shared(std::size_t k, double t) const;

  std::shared_ptr<const SessionInfo> info_;
  StepObserver* const observer_;
  std::vector<Run> runs_;                 // never empty
  std::vector<ScheduledCommand> log_;
  std::vector<RunnerEvent> own_events_;   // the stepper's: another run's refusal of a command
};

}  // namespace hstsim::runtime
