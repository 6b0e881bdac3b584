#pragma once
// What every connection shares: the API, the sessions, the guard, the metrics, the limits. Each
// session keeps the WebSocket clients watching it (LiveSession), which the broadcaster fans out to.

#include <atomic>
#include <memory>
#include <string>

#include "server/http/api.hpp"
#include "server/http/base_path.hpp"
#include "server/http/request_guard.hpp"
#include "server/http/server_metrics.hpp"
#include "server/http/session_registry.hpp"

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
  ServerState(SessionRegistry& sessions_in, Api& api_in, RequestGuard& guard_in, ServerMetrics& metrics_in,
              SessionLimits limits_in, BasePath base_path_in = BasePath())
      : sessions(sessions_in), api(api_in), guard(guard_in), metrics(metrics_in), limits(limits_in),
        base_path(std::move(base_path_in)) {}

  SessionRegistry& sessions;
  Api& api;
  RequestGuard& guard;
  ServerMetrics& metrics;
  const SessionLimits limits;
  const BasePath base_path;  // where a proxy mounts the server; "/" without one

  std::atomic<std::size_t> connections{0};  // TCP connections open (HTTP and WebSocket)
  std::atomic<bool> stopping{false};
};

}  // namespace hstsim::http
