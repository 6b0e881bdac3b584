#pragma once
// One WebSocket connection, whatever it speaks (ws_protocol.hpp: the dashboard's on /ws,
// Foxglove's on /foxglove). Outgoing traffic has three lanes, written in this order of priority:
// control messages (answers, events) in a bounded queue; the stream (the ticks' samples) in a
// short queue of at most SessionLimits::ws_stream_depth ticks, beyond which the oldest unsent tick
// is dropped, so that a client held up for a moment (by its history, a busy machine) gets every
// batch a little late, and a slow client loses old samples but never stalls the simulation or the
// others; and bulk frames (a history in parts), sent when neither of the others waits. One write in flight; a write that does not
// finish within the write timeout, or more than 4 MiB of unsent control messages, cuts the client.

#include <deque>
#include <memory>
#include <string>

#include "server/http/beast.hpp"
#include "server/http/server_state.hpp"
#include "server/http/ws_protocol.hpp"

namespace hstsim::http {

class WebSocketSession : public WsPeer, public std::enable_shared_from_this<WebSocketSession> {
 public:
  /// `subprotocol`: the Sec-WebSocket-Protocol to answer with ("" for none).
  WebSocketSession(tcp::socket&& socket, std::shared_ptr<ServerState> state, std::unique_ptr<WsProtocol> protocol,
                   std::string subprotocol = "");
  ~WebSocketSession() override;

  void run(bhttp::request<bhttp::string_body> upgrade);

  // Any thread: they post onto the session's strand.
  void send_control(WsFrame frame) override;
  void deliver(std::shared_ptr<const Broadcast> tick);
  void close();

 private:
  void on_accept(beast::error_code ec);
  void do_read();
  void on_read(beast::error_code ec, std::size_t bytes);
  void close_oversize();  // 1009, sent so that a client still writing gets it
  void flush(WsOutput& out);
  void queue_control(WsFrame frame);
  void do_write();
  void on_write(beast::error_code ec, std::size_t bytes);
  void fail();
  void stop_sending();  // out of the broadcast, nothing queued

  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<ServerState> state_;
  std::unique_ptr<WsProtocol> protocol_;  // strand only
  const std::string subprotocol_;
  beast::flat_buffer buffer_;
  net::steady_timer write_deadline_;
  // Strand only.
  std::deque<WsFrame> control_;
  std::size_t control_bytes_ = 0;
  std::deque<WsFrame> stream_;
  std::deque<std::size_t> stream_ticks_;  // frames of stream_ per tick, oldest first (front: unsent ones)
  std::deque<WsFrame> bulk_;  // shared frames (the memoized history): not counted in control_bytes_
  std::shared_ptr<const std::string> writing_;
  bool open_ = false;
  bool closed_ = false;
};

}  // namespace hstsim::http
