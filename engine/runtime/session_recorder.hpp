#pragma once
// SessionRecorder: the recording of a live session, what readers get of it. On the stepping
// thread it watches the stepper (a StepObserver): each run's history at the history rate, the
// stream rows for dashboards, the session log, handed over in pieces. For readers on any thread
// it keeps them with the SessionInfo they are of, under one lock: a history, a stream batch or an
// export read from it is of one load, named by that load.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/runtime/history_store.hpp"
#include "engine/runtime/session_info.hpp"
#include "engine/runtime/session_stepper.hpp"

namespace hstsim::runtime {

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
  std::shared_ptr<const SessionInfo> session;  // the load these rows are of
};

/// One run's history with its name ("" without a comparison).
struct RunHistory {
  std::string name;
  HistoryColumns columns;
};

/// Every run's history over one range, read together, with the load they are of.
struct SessionHistories {
  std::shared_ptr<const SessionInfo> session;
  std::vector<RunHistory> runs;  // run 0 first
};

/// One run's history, found by name in the load it was read from.
struct RunHistoryRead {
  std::shared_ptr<const SessionInfo> session;
  std::optional<std::size_t> run;  // nullopt: `session` has no run of the name asked for
  HistoryColumns columns;
};

class SessionRecorder final : public StepObserver {
 public:
  explicit SessionRecorder(HistoryStore::Options history) : history_options_(history) {}

  // The stepping thread.
  void on_start(SessionStepper& s) override;
  void on_point(SessionStepper& s, std::size_t k) override;
  void on_round(SessionStepper& s, std::size_t lead) override;
  void on_command(SessionStepper& s, const ScheduledCommand& logged) override;
  /// Hands what was recorded since the last flush to the readers.
  void flush();

  // Readers, any thread.
  /// The load being recorded.
  std::shared_ptr<const SessionInfo> session() const;
  /// Run `run`'s history (0 = the primary; past the runs: empty).
  HistoryColumns history(std::size_t run, double t0, double t1, std::size_t max_points) const;
  /// The history of the run named `name` (nullopt: run 0).
  RunHistoryRead history(const std::optional<std::string_view>& name, double t0, double t1, std::size_t max_points) const;
  SessionHistories histories(double t0, double t1, std::size_t max_points) const;
  /// The rows since the last take, thinned to at most `max_samples` (>= 2).
  StreamBatch take_stream(std::size_t max_samples);
  /// The session with every command applied since the load or reset, to where the histories reach.
  RecordedSession recorded_session() const;
  /// The session as loaded: none of the commands applied since; `t` is 0.
  RecordedSession loaded_session() const;
  std::size_t memory_bytes() const;

 private:
  /// The stepping thread's part of one run's recording.
  struct Track {
    double next_t = 0.0;
    double last_t = std::numeric_limits<double>::quiet_NaN();
    bool fresh = false;                // the last point reached was recorded
    LightSample light;
    std::vector<LightSample> pending;  // history records not handed over yet (one run: its stream rows too)
  };
  /// Records run k's point when the history rate says so; true if it did.
  bool record(SessionStepper& s, std::size_t k);
  /// After a round whose lead recorded at `t`: one stream row per run (NaN rows for runs that
  /// have no record at t: they have ended). One run keeps none: its rows are its records.
  void record_stream_row(double t);
  /// Run k's rows for the stream, not handed over yet.
  const std::vector<LightSample>& stream_rows(std::size_t k) const;
  HistoryColumns query(std::size_t run, double t0, double t1, std::size_t max_points) const;  // mu_ held

  const HistoryStore::Options history_options_;

  // Stepping thread only.
  std::vector<Track> tracks_;
  std::vector<std::vector<LightSample>> pending_stream_;  // one per run (empty for one run)

  // Guarded by mu_ (the stepping thread writes, any thread reads).
  mutable std::mutex mu_;
  std::shared_ptr<const SessionInfo> info_;
  std::vector<ScheduledCommand> log_;   // the stepper's log, as handed over
  std::vector<HistoryStore> histories_; // one per run
  std::vector<std::vector<LightSample>> streams_;  // one per run, row for row
  std::uint64_t stream_seq_ = 0;
};

}  // namespace hstsim::runtime
