#pragma once
// The live stream to dashboards, without Beast: at a fixed rate (30 Hz) on a wall clock, one batch
// of the samples the runner recorded since the previous tick (thinned to at most 64, keeping the
// peaks of e), built once for every session, and the events since the previous tick. The server's
// one timer ticks every session's broadcaster together, when its TickSchedule says (a schedule
// per session would be as many timers); tests drive it with a synthetic clock.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/runtime/sim_runner.hpp"
#include "server/http/tick_delivery.hpp"

namespace hstsim::http {

/// A message of the Foxglove channels: its log time and its JSON payload.
struct StampedPayload {
  std::uint64_t log_time_ns = 0;  // ns, simulated time
  std::string json;
};

/// One event of a tick, for both kinds of session: /ws sends `json` as it is, Foxglove wraps the
/// same text in a message stamped `log_time_ns`.
struct BroadcastEvent {
  /// Its seq, so that a session leaves out what its hello counted (a session registered between
  /// the event and the tick that takes it).
  std::uint64_t seq = 0;
  std::uint64_t log_time_ns = 0;  // ns, simulated time
  std::shared_ptr<const std::string> json;  // the event message (server/INTERFACES.md, "Events")
};

/// What one tick sends, built once for every session: /ws sessions take `batch` and `events`,
/// Foxglove sessions the per-message payloads, the events and the gains.
struct Broadcast {
  std::shared_ptr<const std::string> batch;                // null: nothing new, or nobody listening
  std::shared_ptr<const std::string> batch_binary;         // the same batch, compact (columns_frame.hpp)
  std::vector<BroadcastEvent> events;                      // in the order they happened
  std::vector<StampedPayload> samples;                     // the batch's samples, one message each
  /// A comparison's runs as the tick's snapshot has them: their names (Snapshot::runs, the primary
  /// first; empty without a comparison) and that snapshot's version, always set, so that a
  /// Foxglove session tells its client when runs appear or vanish (a snapshot older than the one a
  /// session opened with says nothing: it was read before the session advertised its channels).
  std::uint64_t version = 0;
  std::vector<std::string> runs;
  /// Aligned with `runs`: each run's rows of the batch (the primary's are `samples`' rows), one
  /// message each, stamped like `samples`. Empty when there is no batch, or when the batch and the
  /// snapshot disagree on the runs (a scenario loaded between reading one and the other): no row
  /// goes out under another run's name.
  std::vector<std::vector<StampedPayload>> run_samples;
  std::shared_ptr<const runtime::Snapshot> gains_changed;  // the snapshot, when its gains differ
                                                           // from the previous tick's; else null
  /// Held by each session until its batch of this tick has left (tick_delivery.hpp); null when
  /// nobody measures it (the server sets it for a tick with a batch).
  std::shared_ptr<const TickDelivery> delivery;
};

class StreamBroadcaster {
 public:
  explicit StreamBroadcaster(runtime::SimRunner& runner);

  /// One tick for `listeners` sessions, at Unix time `wall_ms` (the batch's "wall"). The runner's
  /// stream is taken even when nobody listens, so that a dashboard joining later gets the recent
  /// history (in its hello), not a backlog. A batch goes out when there are new samples or a new
  /// snapshot (a command applied while paused); batches are numbered as sent, so that a gap at a
  /// client is a batch it lost.
  Broadcast tick(std::size_t listeners, double wall_ms);

 private:
  runtime::SimRunner& runner_;
  std::uint64_t last_version_ = 0;
  std::uint64_t sent_batches_ = 0;
  std::uint64_t last_event_ = 0;
  std::string last_gains_;  // GET /api/gains's object as text, at the previous tick
};

}  // namespace hstsim::http
