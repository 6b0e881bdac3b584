#pragma once
// What a WebSocket connection speaks, apart from the transport: WebSocketSession (Beast) owns the
// socket, the two outgoing lanes, the limits and the timeouts; a WsProtocol decides what the
// client gets on open, how its messages are answered and what of each broadcast tick it sees.
// Two protocols share the transport: the dashboard's (/ws, dashboard_protocol.hpp) and
// Foxglove's (/foxglove, foxglove_protocol.hpp). Beast-free, so that they are tested without
// sockets.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "server/http/stream_broadcaster.hpp"

namespace hstsim::http {

/// One WebSocket message to send.
struct WsFrame {
  std::shared_ptr<const std::string> data;
  bool binary = false;

  static WsFrame text(std::string s) { return {std::make_shared<const std::string>(std::move(s)), false}; }
  static WsFrame bytes(std::string s) { return {std::make_shared<const std::string>(std::move(s)), true}; }
};

/// What one call of a protocol sends: control frames (answers, events; bounded queue, never
/// dropped), stream frames (a tick's samples; replaced by the next tick's when unsent) and bulk
/// frames (a history in parts: never dropped, shared by many sessions so not counted against the
/// control limit, and sent only when no control or stream frame waits, so that a history never
/// holds back the live batches by more than one part).
struct WsOutput {
  std::vector<WsFrame> control;
  std::vector<WsFrame> stream;
  std::vector<WsFrame> bulk;
};

/// The connection as a protocol sees it, for answers that come later (a command's result from
/// the simulation thread). Any thread.
/// Why a watch-only connection's command is refused (the dashboard's and Foxglove's alike).
inline constexpr const char* kWatchOnly =
    "this connection only watches the session: connect with its token (?token=) to steer it";

class WsPeer {
 public:
  virtual ~WsPeer() = default;
  virtual void send_control(WsFrame frame) = 0;
};

/// Called on the session's strand only, one call at a time.
class WsProtocol {
 public:
  virtual ~WsProtocol() = default;
  /// The connection is open; `peer` outlives nothing (hold it weakly).
  virtual void open(std::weak_ptr<WsPeer> peer, WsOutput& out) = 0;
  /// A message from the client (text or binary).
  virtual void message(std::string_view data, bool binary, WsOutput& out) = 0;
  /// One tick of the live stream.
  virtual void broadcast(const Broadcast& b, WsOutput& out) = 0;
};

}  // namespace hstsim::http
