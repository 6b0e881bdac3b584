#pragma once
// LiveSession: one session a server serves. Its runner (the root session's is the caller's, a
// created one owns its own), what is made once per published snapshot for its readers (the
// state's body, the WebSocket history), its stream, the WebSocket clients watching it, and when
// it was last used. Beast-free: a client is a StreamClient, which the WebSocket session is.
//
// Who may do what: a session's id is the right to watch it, its token the right to steer it
// (RequestGuard::steer). The root session keeps the rules of a server without sessions: the
// operator's --token, when set, for everything that changes it.

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "engine/runtime/sim_runner.hpp"
#include "engine/runtime/wall_clock.hpp"
#include "server/http/snapshot_memo.hpp"
#include "server/http/state_cache.hpp"
#include "server/http/stream_broadcaster.hpp"
#include "server/http/ws_protocol.hpp"

namespace hstsim::http {

/// A connection that watches a session's stream.
class StreamClient {
 public:
  virtual ~StreamClient() = default;
  /// One tick of the stream; any thread.
  virtual void deliver(std::shared_ptr<const Broadcast> tick) = 0;
  /// Close the connection (going away); any thread.
  virtual void close() = 0;
};

class LiveSession {
 public:
  /// The root session, over `runner` (which must outlive it); `foxglove_id` is what Foxglove's
  /// serverInfo.sessionId says for it.
  /// `clock` (which must outlive it) tells its idle time.
  LiveSession(runtime::SimRunner& runner, std::string foxglove_id, const runtime::WallClock& clock);
  /// A created session with its own runner; its id and token are given (SessionRegistry makes them).
  LiveSession(std::string id, std::string token, std::unique_ptr<runtime::SimRunner> runner, const runtime::WallClock& clock);
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  bool is_root() const { return id_.empty(); }
  /// "" for the root session. Never logged, never a metric label.
  const std::string& id() const { return id_; }
  const std::string& token() const { return token_; }
  const std::string& foxglove_id() const { return foxglove_id_; }
  runtime::SimRunner& runner() const { return runner_; }
  const StateCache& state() const { return state_; }
  /// The broadcast strand only.
  StreamBroadcaster& broadcaster() { return broadcaster_; }

  SnapshotMemo<FrameList> histories;         // the /ws history messages (one per run) per published snapshot
  SnapshotMemo<FrameList> binary_histories;  // the same history in the compact encoding's parts

  // Any thread.
  void join(const std::shared_ptr<StreamClient>& c);
  void leave(const StreamClient* c);
  std::vector<std::weak_ptr<StreamClient>> clients() const;
  std::size_t client_count() const;
  /// A request reached the session (or a client left it): its idle time starts again.
  void touch() { last_active_.store(clock_.now().time_since_epoch().count()); }
  runtime::WallClock::time_point last_active() const {
    return runtime::WallClock::time_point(runtime::WallClock::duration(last_active_.load()));
  }
  /// Ends the session: stops its own runner (commands not yet applied are dropped) and closes its
  /// clients. Not from a completion of its runner's commands (it waits for the slice that runs
  /// it). Idempotent; the root's runner is the caller's.
  void end();

 private:
  /// The runner's publications go to state_ (StateCache::published).
  void serialize_where_published();

  const std::string id_, token_, foxglove_id_;
  std::unique_ptr<runtime::SimRunner> owned_;  // null for the root
  runtime::SimRunner& runner_;
  const runtime::WallClock& clock_;
  StateCache state_;
  StreamBroadcaster broadcaster_;
  std::atomic<runtime::WallClock::duration::rep> last_active_;
  mutable std::mutex mu_;
  std::vector<std::pair<const StreamClient*, std::weak_ptr<StreamClient>>> clients_;  // guarded by mu_
};

}  // namespace hstsim::http
