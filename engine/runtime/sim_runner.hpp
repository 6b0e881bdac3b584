#pragma once
// SimRunner: the one facade between the server and a live session. It paces the session's
// stepping (SessionStepper) against a wall clock (the steady clock, unless the options give a
// synthetic one) at 1x..1000x or as fast as it goes, applies commands from a bounded queue only
// at step boundaries, and publishes what readers need (the latest snapshot; the history and the
// stream through the SessionRecorder; the EventLog) without ever making a reader wait on a step.
// Every artifact carries the SessionInfo of the load it is of. No Beast, no JSON: the server
// adapts.
//
// Threads: a runner is a task of a SimScheduler (sim_scheduler.hpp): the server's pool, shared by
// every session, or one of its own with one thread when the options give none. Whichever worker
// runs a slice owns the stepper for that slice; slices never overlap. Everything public is
// callable from any thread. Shared members say which threads touch them.

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/simulation.hpp"
#include "engine/runtime/event_log.hpp"
#include "engine/runtime/history_store.hpp"
#include "engine/runtime/pacer.hpp"
#include "engine/runtime/runner_command.hpp"
#include "engine/runtime/session_info.hpp"
#include "engine/runtime/session_recorder.hpp"
#include "engine/runtime/session_stepper.hpp"
#include "engine/runtime/sim_scheduler.hpp"
#include "engine/runtime/wall_clock.hpp"

namespace hstsim::runtime {

struct FaultView {
  FaultSpec spec;
  bool active = false;   // acting now
  bool pending = false;    // starts later
  bool cancelled = false;  // repaired before it started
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
  std::shared_ptr<const std::vector<ModeView>> modes;  // session->modes (shared: fixed per load)
  std::shared_ptr<const SessionInfo> session;          // the load this is of
  /// Every run, run 0 (whose fields are the ones above) first: one for a single run.
  /// `t` above is the session's time: the furthest any run has got.
  std::vector<RunView> runs;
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
  /// Wall time per slice at max speed (and per burst of a long step command) before commands
  /// are read and the other sessions on the scheduler get a turn.
  std::chrono::milliseconds burst{4};
  /// Wall time at least between two slices of a paced run: at 10x and beyond a step is due every
  /// 0.1 ms or less, and a slice per step would cost more in scheduling than in stepping. The
  /// run is never ahead of the clock; it trails it by up to this much between slices.
  std::chrono::microseconds pace_interval{2000};
  /// What pacing, the 50 Hz snapshots and the real-time factor measure wall time with; null: the
  /// scheduler's clock, or the steady clock. Must outlive the runner.
  const WallClock* clock = nullptr;
  /// The pool that steps the runner (its clock is the runner's: `clock`, if set, must be it);
  /// null: the runner makes its own, with one thread. Must outlive the runner.
  SimScheduler* scheduler = nullptr;
};

class SimRunner : private SimScheduler::Task {
 public:
  using RunHistory = runtime::RunHistory;
  using RecordedSession = runtime::RecordedSession;

  /// Adds the runner to its scheduler with `scenario` loaded and paused (validate it first).
  /// Throws std::invalid_argument when the options give a scheduler on another clock.
  explicit SimRunner(Scenario scenario, RunnerOptions options = {}) : SimRunner(LoadScenario{std::move(scenario), {}}, options) {}
  /// The same with a comparison loaded (LoadScenario::compare).
  explicit SimRunner(LoadScenario initial, RunnerOptions options = {});
  ~SimRunner();
  SimRunner(const SimRunner&) = delete;
  SimRunner& operator=(const SimRunner&) = delete;

  /// Queues a command and wakes the runner (a paused or paced one gets a slice at once, ahead of
  /// max-speed sessions); `done` is called on the worker once it was applied or refused and the
  /// snapshot showing its effect is published.
  /// Returns false (and does not call `done`) when the queue is full.
  bool submit(RunnerCommand command, Completion done = {});

  std::shared_ptr<const Snapshot> latest() const;
  /// What to do with each snapshot as it is published (the server serializes it for its readers):
  /// called on the worker just before latest() gives it (what the hook makes is there for the first
  /// reader), outside latest()'s lock. Null: nothing. Returns once a call of the hook it replaces
  /// has ended, so that what that hook refers to may go then. Not from a hook.
  using PublishHook = std::function<void(const std::shared_ptr<const Snapshot>&)>;
  void on_publish(PublishHook hook);
  /// The primary run's history (run 0).
  HistoryColumns history(double t0, double t1, std::size_t max_points) const { return history(0, t0, t1, max_points); }
  /// The history of a comparison's run `run` (0 = the primary; an index past the runs: empty).
  HistoryColumns history(std::size_t run, double t0, double t1, std::size_t max_points) const {
    return recorder_.history(run, t0, t1, max_points);
  }
  /// The history of the run named `name` (nullopt: the primary), found in the load it is read from.
  RunHistoryRead history(const std::optional<std::string_view>& name, double t0, double t1, std::size_t max_points) const {
    return recorder_.history(name, t0, t1, max_points);
  }
  /// The names of a comparison's runs, the primary first; empty without a comparison.
  std::vector<std::string> run_names() const { return recorder_.session()->names(); }
  /// The load the session is of now.
  std::shared_ptr<const SessionInfo> session() const { return recorder_.session(); }
  /// Every run's history over the same range, the primary first, read together with the load
  /// they are of: separate calls could straddle a scenario load and mix two sessions' runs.
  SessionHistories histories(double t0, double t1, std::size_t max_points) const {
    return recorder_.histories(t0, t1, max_points);
  }
  /// The samples since the last call, thinned to at most stream_max_samples.
  StreamBatch take_stream() { return recorder_.take_stream(std::max<std::size_t>(opt_.stream_max_samples, 2)); }
  std::vector<RunnerEvent> events_since(std::uint64_t seq) const { return events_.since(seq); }
  std::uint64_t last_event_seq() const { return events_.last_seq(); }
  /// The live session as a scenario: the scenario as loaded, with every command applied since
  /// (reset or load) in its schedule at the simulated time it took effect. `hstsim run` replays
  /// it bit for bit.
  Scenario export_session() const { return export_recorded_session().scenario; }
  /// The same export, with the time up to which the history holds the run, read together: a
  /// replay of `scenario` to `t` is the run so far.
  RecordedSession export_recorded_session() const { return recorder_.recorded_session(); }
  /// The scenario (and a comparison's runs) as loaded: the file's own schedule, none of the
  /// commands applied since; `t` is 0.
  RecordedSession loaded_session() const { return recorder_.loaded_session(); }
  RunnerStats stats() const;

  /// Takes the runner off its scheduler (waiting for a slice in progress) and drops unanswered
  /// commands (their completions are destroyed, not called); also done by the destructor. Call it
  /// before destroying what completions refer to; not from a completion.
  void stop();

 private:
  struct Queued {
    RunnerCommand command;
    Completion done;
  };
  // One slice: apply what is queued, step to where the pacer says (at max speed: a burst),
  // publish at 50 Hz, and say when the next slice is due. apply_queued returns false on stop().
  SimScheduler::Next run_slice(WallClock::time_point yield_by) override;
  SimScheduler::Next next_slice(WallClock::time_point now) const;
  bool apply_queued();
  void advance_paced(WallClock::time_point now);
  /// `stopped`: the run ended by itself in this slice (finished or diverged).
  void publish_if_due(WallClock::time_point now, bool stopped);

  // Commands; each returns the refusal, if any.
  CommandResult apply(Queued& q);
  std::optional<Error> control(const Control& c);
  /// Starts a step command: its first burst runs now, the rest in the slices that follow.
  std::optional<Error> start_step(std::uint64_t steps);
  /// One burst of the step command in progress; when it ends, its event, publication and answer.
  void continue_step();
  /// Whether the step command in progress has taken its steps, or every run has ended.
  bool step_ended() const;
  /// Its publication and answer.
  void finish_step();
  std::optional<Error> set_speed(const Speed& s);
  std::optional<Error> load(LoadScenario l);

  /// Steps until max_steps were taken, the run reaches `target` (s simulated) or ends, or the wall
  /// clock passes `deadline` (checked every 64 steps); returns the steps taken.
  std::uint64_t run_burst(std::uint64_t max_steps, double target, WallClock::time_point deadline);
  /// Where a burst that could go on (max speed, a step command) ends: a burst after `now`, or
  /// earlier when another session falls due (the slice's yield_by).
  WallClock::time_point open_burst_end(WallClock::time_point now) const;
  void record_lag(double lag_ms);
  /// The stepper's events into the log.
  void drain_events();
  /// Adds a runner event (t filled in here).
  void add_event(RunnerEvent e);
  /// A new snapshot of the run as it stands at wall time `now`.
  void publish(WallClock::time_point now);
  /// Simulated over wall seconds over the last second, the run being at `sim_t` at `now` (0 when
  /// not running).
  double realtime_factor(double sim_t, WallClock::time_point now);

  const RunnerOptions opt_;
  std::unique_ptr<SimScheduler> own_scheduler_;  // when the options give none
  SimScheduler& scheduler_;
  const WallClock& clock_;
  EventLog events_;              // thread-safe
  SessionRecorder recorder_;     // thread-safe for readers; watches the stepper

  // The slices only.
  std::uint64_t epoch_ = 0;      // of the last load
  SessionStepper stepper_;       // after recorder_, which it tells from its construction on
  std::vector<RunnerEvent> drained_;
  Pacer pacer_;
  bool running_ = false;
  std::deque<std::pair<WallClock::time_point, double>> rtf_window_;
  WallClock::time_point last_publish_{};
  WallClock::time_point yield_by_ = WallClock::time_point::max();  // the slice's, from the scheduler
  std::uint64_t command_seq_ = 0;
  /// A step command in progress. It runs over as many slices as it needs, each a bounded burst as
  /// a max-speed slice is, so that it holds a worker no longer than one; it is still one command:
  /// the commands queued after it wait until it ends.
  struct Stepping {
    std::uint64_t steps = 0, taken = 0;
    CommandResult result;
    Completion done;
  };
  std::optional<Stepping> stepping_;

  // Guarded by mu_ (the slices write, any thread reads).
  mutable std::mutex mu_;
  std::deque<Queued> queue_;
  bool stop_ = false;
  std::shared_ptr<const Snapshot> snapshot_;
  RunnerStats stats_;                // its pacing_p99_ms aside, which stats() works out
  std::vector<double> lag_samples_;  // wall ms, ring for the p99
  std::size_t lag_next_ = 0;
  std::uint64_t snapshot_version_ = 0;

  // Its own lock, held while the hook runs: latest() never waits on it, on_publish() does.
  std::mutex hook_mu_;
  PublishHook hook_;  // guarded by hook_mu_
};

}  // namespace hstsim::runtime
