#pragma once
// What every session shares: the runner, the API, the guard, the metrics, and the set of open
// WebSocket sessions the broadcaster fans out to. Sessions register on open and leave on close;
// the broadcaster copies weak pointers under the mutex and sends after releasing it.

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/runtime/sim_runner.hpp"
#include "server/http/api.hpp"
#include "server/http/base_path.hpp"
#include "server/http/request_guard.hpp"
#include "server/http/server_metrics.hpp"
#include "server/http/snapshot_memo.hpp"

namespace hstsim::http {

class WebSocketSession;

struct SessionLimits {
  std::size_t max_connections = 1024;
  std::size_t max_body = Api::kMaxBody;      // bytes
  std::size_t max_ws_message = 1 << 20;      // bytes; larger messages close with 1009
  std::size_t max_control_bytes = 4 << 20;   // answers/events queued for one client before it is cut
  int read_timeout_s = 15;                   // a request must arrive within this (slowloris)
  int ws_idle_timeout_s = 30;                // no frame from the client: ping, then close
  int ws_write_timeout_s = 10;               // a write that does not finish: the client is cut
  int ws_send_buffer = 128 * 1024;           // bytes, SO_SNDBUF of a WebSocket connection
  std::size_t ws_stream_depth = 4;           // ticks (~33 ms each) of the stream queued for a client
                                             // that is behind before its oldest is dropped
};

class ServerState {
 public:
  ServerState(runtime::SimRunner& runner_in, Api& api_in, RequestGuard& guard_in, ServerMetrics& metrics_in,
              SessionLimits limits_in, BasePath base_path_in = BasePath())
      : runner(runner_in), api(api_in), guard(guard_in), metrics(metrics_in), limits(limits_in),
        base_path(std::move(base_path_in)),
        session_id(std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
            std::chrono::system_clock::now().time_since_epoch()).count())) {}

  runtime::SimRunner& runner;
  Api& api;
  RequestGuard& guard;
  ServerMetrics& metrics;
  const SessionLimits limits;
  const BasePath base_path;  // where a proxy mounts the server; "/" without one
  const std::string session_id;  // this process (Unix ms at start): Foxglove's serverInfo.sessionId

  // Any thread.
  void join(const std::shared_ptr<WebSocketSession>& s);
  void leave(WebSocketSession* s);
  std::vector<std::weak_ptr<WebSocketSession>> sessions() const;
  /// How many are registered, without copying the list.
  std::size_t session_count() const;

  SnapshotMemo<FrameList> histories;        // the /ws history messages (one per compared run) per published snapshot (DashboardProtocol)
  SnapshotMemo<FrameList> binary_histories;  // the same history in the compact encoding's parts

  std::atomic<std::size_t> connections{0};  // TCP connections open (HTTP and WebSocket)
  std::atomic<bool> stopping{false};

 private:
  mutable std::mutex mu_;
  std::vector<std::pair<WebSocketSession*, std::weak_ptr<WebSocketSession>>> sessions_;
};

}  // namespace hstsim::http
