#pragma once
// SimRunner: the one facade between the server and the simulation. It owns the Simulation on a
// thread of its own, steps it paced against a wall clock (the steady clock, unless the options
// give a synthetic one) at 1x..1000x or as fast as it goes, applies commands from a bounded
// queue only at step boundaries, and publishes what readers need (latest snapshot, history, the
// stream of samples for dashboards, events) without ever making a reader wait on a step. No
// Beast, no JSON: the server adapts.
//
// Threads: the simulation thread runs loop(); everything public is callable from any thread.
// Shared members say which threads touch them.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/lyapunov_monitor.hpp"
#include "engine/core/run_metrics.hpp"
#include "engine/core/simulation.hpp"
#include "engine/runtime/history_store.hpp"
#include "engine/runtime/pacer.hpp"
#include "engine/runtime/runner_command.hpp"
#include "engine/runtime/wall_clock.hpp"

namespace hstsim::runtime {

struct FaultView {
  FaultSpec spec;
  bool active = false;   // acting now
  bool pending = false;    // starts later
  bool cancelled = false;  // repaired before it started
};

/// A mode of the loaded scenario, as outputs name it.
struct ModeView {
  double from = 0.0;  // s; NaN for a mode that starts by position
  std::optional<double> at_position;  // m, a mode by position (ModeSpec::at_position)
  std::string label;  // mode_label()
};

/// One run of a comparison as it stands (Snapshot::runs).
struct RunView {
  std::string name;
  ControllerSpec controller;
  SimStatus status;
  Sample sample;         // V2 annotated
  RunMetrics metrics;    // so far, as `hstsim run` computes them over the whole run
  std::uint64_t steps = 0;
};

/// An immutable picture of the run at one step boundary, for REST handlers and late joiners.
struct Snapshot {
  std::uint64_t version = 0;  // increases with every publication
  double t = 0.0;             // s simulated
  bool running = false;
  double speed = 1.0;         // factor; 0 when max
  bool max_speed = false;
  std::string scenario;
  SimStatus status;
  Sample sample;
  std::vector<FaultView> faults;
  ControllerSpec controller;
  DesignBounds bounds;
  int motors = 0;
  double realtime_factor = 0.0;  // simulated / wall seconds over the last second
  std::uint64_t steps = 0;
  double output_every = 0.1;     // s
  double duration = 0.0;         // s
  std::shared_ptr<const std::vector<ModeView>> modes;  // of the scenario loaded (shared: fixed per load)
  /// A comparison's runs, the primary (whose fields are the ones above) first; empty otherwise.
  /// `t` above is the session's time: the furthest any run has got.
  std::vector<RunView> runs;
};

/// Something that happened, for event logs: the engine's events plus the runner's own.
/// Besides its sentence, each carries the fields of its kind (server/INTERFACES.md, "Events");
/// the others keep their defaults.
struct RunnerEvent {
  std::uint64_t seq = 0;
  double t = 0.0;      // s simulated
  std::string kind;    // mode, fault_start, fault_end, fault_injected, fault_repaired, gains,
                       // command_error, diverged, finished, control, speed, scenario
  std::string text;    // a sentence for a log
  int id = 0;          // fault events: the fault id; mode: the mode's index from 0
  int mode = 0;                               // mode: the mode, from 1
  std::string label;                          // mode: its mode_label()
  int motor = 0;                              // fault events: 1..n
  std::optional<FaultSpec::Kind> fault_kind;  // fault events
  double from = 0.0, to = kInf;               // fault events: the fault's interval [s]
  std::optional<GainUpdate> gains;            // gains: the update applied
  std::optional<Error> error;                 // command_error: why
  std::string reason;                         // diverged: why
  std::string action;                         // control: start, pause, step, reset
  std::uint64_t steps = 0;                    // control step: the steps taken
  std::optional<double> speed;                // speed: the factor; unset: as fast as it goes
  std::string scenario;                       // scenario: the name of the one loaded
  /// In a comparison, the run an event of one run is about (diverged, finished, gains,
  /// command_error, and mode for a mode by position); empty for what all runs share.
  std::string run;
};

/// New samples for live dashboards since the previous take.
struct StreamBatch {
  std::uint64_t seq = 0;                 // batch number
  std::vector<LightSample> samples;
  std::size_t skipped = 0;               // samples thinned out to keep the batch small
  int xi = 0;                            // xi channels the run fills (see HistoryColumns)
  /// A comparison's other runs (all but the primary, whose rows are `samples`), by name, each
  /// row for row at the times of `samples`: a run that has ended has NaN rows (t set), as the
  /// primary has once it ended while the others go on. Empty without a comparison.
  std::vector<std::string> run_names;
  std::vector<std::vector<LightSample>> runs;
  /// The primary's name in a comparison (whose rows are `samples`); empty without one.
  std::string primary;
};

struct RunnerStats {
  std::uint64_t steps = 0;               // integrator steps since the process started
  std::uint64_t commands = 0, commands_refused = 0, queue_full = 0;
  std::uint64_t pacing_resyncs = 0;      // times the pacer fell too far behind and re-anchored
  double realtime_factor = 0.0;
  double pacing_p99_ms = 0.0;            // 99th percentile of |target - simulated| in wall ms
  std::size_t history_bytes = 0;
};

struct RunnerOptions {
  HistoryStore::Options history;
  std::size_t queue_capacity = 256;
  std::size_t stream_max_samples = 64;   // per batch taken
  std::size_t event_capacity = 2000;
  std::chrono::milliseconds burst{4};    // wall time per burst of steps before commands are read
  /// What pacing, the 50 Hz snapshots and the real-time factor measure wall time with; null: the
  /// steady clock. Must outlive the runner.
  const WallClock* clock = nullptr;
};

class SimRunner {
 public:
  /// Starts the simulation thread with `scenario` loaded and paused (validate it first).
  explicit SimRunner(Scenario scenario, RunnerOptions options = {}) : SimRunner(LoadScenario{std::move(scenario), {}}, options) {}
  /// The same with a comparison loaded (LoadScenario::compare).
  explicit SimRunner(LoadScenario initial, RunnerOptions options = {});
  ~SimRunner();
  SimRunner(const SimRunner&) = delete;
  SimRunner& operator=(const SimRunner&) = delete;

  /// Queues a command; `done` is called on the simulation thread once it was applied or refused
  /// and the snapshot showing its effect is published.
  /// Returns false (and does not call `done`) when the queue is full.
  bool submit(RunnerCommand command, Completion done = {});

  std::shared_ptr<const Snapshot> latest() const;
  /// The primary run's history (run 0).
  HistoryColumns history(double t0, double t1, std::size_t max_points) const { return history(0, t0, t1, max_points); }
  /// The history of a comparison's run `run` (0 = the primary; an index past the runs: empty).
  HistoryColumns history(std::size_t run, double t0, double t1, std::size_t max_points) const;
  /// The names of a comparison's runs, the primary first; empty without a comparison.
  std::vector<std::string> run_names() const;
  /// One run's history with its name ("" without a comparison).
  struct RunHistory {
    std::string name;
    HistoryColumns columns;
  };
  /// Every run's history over the same range, the primary first, read under one lock: all of one
  /// session, where separate calls could straddle a scenario load and mix two sessions' runs.
  std::vector<RunHistory> histories(double t0, double t1, std::size_t max_points) const;
  /// The samples since the last call, thinned to at most stream_max_samples.
  StreamBatch take_stream();
  std::vector<RunnerEvent> events_since(std::uint64_t seq) const;
  std::uint64_t last_event_seq() const;
  /// The live session as a scenario: the scenario as loaded, with every command applied since
  /// (reset or load) in its schedule at the simulated time it took effect. `hstsim run` replays
  /// it bit for bit.
  Scenario export_session() const;
  /// The same export, with the time up to which the history holds the run, read together: a
  /// replay of `scenario` to `t` is the run so far.
  struct RecordedSession {
    Scenario scenario;
    double t = 0.0;  // s: the furthest any run's history reaches
    std::vector<CompareRun> compare;  // a comparison's runs, each with the session's schedule
  };
  RecordedSession export_recorded_session() const;
  /// The scenario (and a comparison's runs) as loaded: the file's own schedule, none of the
  /// commands applied since; `t` is 0.
  RecordedSession loaded_session() const;
  RunnerStats stats() const;

  /// Stops the thread and drops unanswered commands (their completions are destroyed, not
  /// called); also done by the destructor. Call it before destroying what completions refer to.
  void stop();

 private:
  struct Queued {
    RunnerCommand command;
    Completion done;
  };
  /// One simulated run: the only one, or one controller of a comparison.
  struct Lane {
    std::string name;  // "" without a comparison
    std::unique_ptr<Simulation> sim;
    std::unique_ptr<LyapunovMonitor> monitor;  // of sim: the V2 of the history and the snapshot
    MetricsAccumulator metrics;
    /// The length of the step whose end point is not yet in `metrics` (0 for the initial point):
    /// a point is counted when the next step starts, so that a command applied at its instant is
    /// in it, as in a replay, where the schedule applies before the point is measured.
    std::optional<double> unmetered;
    double next_record_t = 0.0;
    double last_record_t = std::numeric_limits<double>::quiet_NaN();
    LightSample light;
    std::vector<LightSample> pending;  // history records not handed over yet (one run: its stream rows too)
  };
  // The simulation thread's loop, one pass: apply what is queued, step to where the pacer says,
  // publish at 50 Hz, sleep until there is work. apply_queued and wait_for_work return false on stop().
  void loop();
  bool apply_queued();
  void advance_paced(WallClock::time_point now);
  /// `stopped`: the run ended by itself in this pass (finished or diverged).
  void publish_if_due(WallClock::time_point now, bool stopped);
  bool wait_for_work();

  // Commands; each returns the refusal, if any.
  CommandResult apply(Queued& q);
  std::optional<Error> control(const Control& c);
  std::optional<Error> step_now(std::uint64_t steps);
  std::optional<Error> set_speed(const Speed& s);
  std::optional<Error> load(LoadScenario l);
  std::optional<Error> engine_command(Command& c, int& fault_id);
  /// A gain update in a comparison: each run that goes on takes the part its law reads.
  std::optional<Error> compared_gains(const GainUpdate& update);

  void reset_simulation();
  /// The controller of run `run` as loaded (0 = the primary; without a comparison, base_'s).
  /// Caller holds mu_; `run` is within the runs.
  const ControllerSpec& controller_of(std::size_t run) const;
  /// Run `run`'s history with its xi count. Caller holds mu_; `run` is within the runs.
  HistoryColumns query_history(std::size_t run, double t0, double t1, std::size_t max_points) const;
  /// The run whose clock the session follows: the first that has not ended (else the primary).
  Lane& lead();
  double time() const;     // the session's simulated time: the furthest any run has got
  bool all_done() const;   // every run has finished or diverged
  /// One lockstep round: the lead steps once, every other live run steps until it is as far;
  /// each records what it reached.
  void step_round();
  /// Steps until max_steps were taken, the run reaches `target` (s simulated) or ends, or the wall
  /// clock passes `deadline` (checked every 64 steps); returns the steps taken.
  std::uint64_t run_burst(std::uint64_t max_steps, double target, WallClock::time_point deadline);
  void record_lag(double lag_ms);
  /// After each step: the lane's history at the history rate; true if it recorded.
  bool record(Lane& lane);
  /// After a round whose lead recorded at `t`: one stream row per run (NaN rows for runs that
  /// have no record at t: they have ended). One run keeps none: its rows are its records.
  void record_stream_row(double t);
  void rerecord();         // after a command: the sample at this instant shows its effect
  void flush_records();    // hands the thread-local records to the shared stores
  void drain_engine_events();
  void drain_engine_events(std::size_t lane);
  /// Whether lane `lane` tells the events all runs share at time t: every lane before it had
  /// ended by then.
  bool tells_shared(std::size_t lane, double t) const;
  std::vector<RunView> run_views() const;
  /// A new snapshot of the run as it stands at wall time `now`.
  void publish(WallClock::time_point now);
  /// Simulated over wall seconds over the last second, the run being at `sim_t` at `now` (0 when
  /// not running).
  double realtime_factor(double sim_t, WallClock::time_point now);
  /// Adds a runner event of `kind` (seq and t filled in here).
  void add_event(RunnerEvent e);

  const RunnerOptions opt_;
  const WallClock& clock_;

  // Simulation thread only.
  std::vector<Lane> lanes_;  // the primary first; never empty after construction
  std::shared_ptr<const std::vector<ModeView>> modes_;  // of the primary's scenario
  Pacer pacer_;
  bool running_ = false;
  std::vector<std::vector<LightSample>> pending_stream_;  // one per lane: rows not handed over yet (empty for one run)
  std::vector<double> lag_samples_;  // wall ms, ring for the p99
  std::size_t lag_next_ = 0;
  std::deque<std::pair<WallClock::time_point, double>> rtf_window_;
  WallClock::time_point last_publish_{};
  std::uint64_t command_seq_ = 0;

  // Guarded by mu_ (simulation thread writes, any thread reads).
  mutable std::mutex mu_;
  std::condition_variable wake_;
  std::deque<Queued> queue_;
  bool stop_ = false;
  Scenario base_;                       // as loaded (reset returns here)
  std::vector<CompareRun> compare_;     // as loaded: a comparison's runs (empty: base_ alone)
  std::vector<ScheduledCommand> log_;   // commands applied since the load or reset
  std::vector<HistoryStore> histories_; // one per lane
  std::vector<std::vector<LightSample>> streams_;  // one per lane, row for row
  std::uint64_t stream_seq_ = 0;
  std::deque<RunnerEvent> events_;
  std::uint64_t event_seq_ = 0;
  std::shared_ptr<const Snapshot> snapshot_;
  RunnerStats stats_;
  std::uint64_t snapshot_version_ = 0;

  std::thread thread_;  // last: starts after everything above is constructed
};

}  // namespace hstsim::runtime
