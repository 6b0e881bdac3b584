#pragma once
// One WebSocket connection, whatever it speaks (ws_protocol.hpp: the dashboard's on /ws,
// Foxglove's on /foxglove). Outgoing traffic has three lanes, written in this order of priority:
// control messages (answers, events) in a bounded queue; the stream (the ticks' samples) in a
// short queue of at most SessionLimits::ws_stream_depth ticks, beyond which the oldest unsent tick
// is dropped, so that a client held up for a moment (by its history, a busy machine) gets every
// batch a little late, and a slow client loses old samples but never stalls the simulation or the
// others; and bulk frames (a history in parts), sent when neither of the others waits. One write in flight; a write that does not
// finish within the write timeout, or more than 4 MiB of unsent control messages, cuts the client.
// The write timeout is one timer per connection that is not armed and cancelled for each write
// (30 writes a second to each of a thousand clients): it wakes when the oldest write it knows of
// would be due, and then cuts the client if the write in flight is older than the timeout, or
// waits for the one in flight, or rests while nothing is being written.

#include <array>
#include <chrono>
#include <deque>
#include <memory>
#include <string>
#include <utility>

#include <boost/asio/compose.hpp>

#include "server/http/beast.hpp"
#include "server/http/server_state.hpp"
#include "server/http/ws_protocol.hpp"

namespace hstsim::http {

/// How long a closing connection may take: the client's close frame after ours, or its end of the
/// connection after a refusal.
inline constexpr std::chrono::seconds kWsClosingTimeout{10};

/// The stream under the WebSocket: a tcp_stream with its own teardown (Beast's customization
/// point, async_teardown below, run after a close frame: a refused message, a protocol error, the
/// end of the closing handshake). Beast's TCP teardown stops at the first read that returns data
/// and closes; with more of the client's message unread, the kernel answers that close with a
/// reset, which discards the close frame before a client that is still writing has read it.
class WsTransport : public beast::tcp_stream {
 public:
  explicit WsTransport(tcp::socket&& socket) : beast::tcp_stream(std::move(socket)) {}
};

namespace detail {

/// As the server, stops sending (the close frame is out); then reads and drops until the peer
/// ends the connection or the closing timeout, and closes.
struct WsDrain {
  WsTransport& stream;
  beast::role_type role;
  std::unique_ptr<std::array<char, 4096>> scratch = std::make_unique<std::array<char, 4096>>();  // survives moves
  bool started = false;

  template <class Self>
  void operator()(Self& self, beast::error_code ec = {}, std::size_t = 0) {
    if (!started) {
      started = true;
      // An error here (the peer already gone) shows in the read, which never completes inline.
      beast::error_code ignored;
      if (role == beast::role_type::server) stream.socket().shutdown(net::socket_base::shutdown_send, ignored);
      stream.expires_after(kWsClosingTimeout);
      return stream.async_read_some(net::buffer(*scratch), std::move(self));
    }
    if (!ec) return stream.async_read_some(net::buffer(*scratch), std::move(self));
    if (ec == net::error::eof) ec = {};
    beast::error_code ignored;
    if (!ec && role == beast::role_type::client) stream.socket().shutdown(net::socket_base::shutdown_send, ignored);
    stream.socket().close(ignored);
    self.complete(ec);
  }
};

}  // namespace detail

/// Found by argument-dependent lookup from Beast's WebSocket operations.
template <class Handler>
void async_teardown(beast::role_type role, WsTransport& stream, Handler&& handler) {
  net::async_compose<Handler, void(beast::error_code)>(detail::WsDrain{stream, role}, handler, stream);
}

class WebSocketSession : public WsPeer, public StreamClient, public std::enable_shared_from_this<WebSocketSession> {
 public:
  /// Watches `session`; `subprotocol`: the Sec-WebSocket-Protocol to answer with ("" for none).
  WebSocketSession(tcp::socket&& socket, std::shared_ptr<ServerState> state, std::shared_ptr<LiveSession> session,
                   std::unique_ptr<WsProtocol> protocol, std::string subprotocol = "");
  ~WebSocketSession() override;

  void run(bhttp::request<bhttp::string_body> upgrade);

  // Any thread: they post onto the session's strand.
  void send_control(WsFrame frame) override;
  void deliver(std::shared_ptr<const Broadcast> tick) override;
  void close() override;

 private:
  void on_accept(beast::error_code ec);
  void do_read();
  void on_read(beast::error_code ec, std::size_t bytes);
  /// `delivery`: the tick that `out.stream` is a batch of, held until that batch has left.
  void flush(WsOutput& out, std::shared_ptr<const TickDelivery> delivery = nullptr);
  void queue_control(WsFrame frame);
  void do_write();
  void on_write(beast::error_code ec, std::size_t bytes);
  void watch_write();  // arms write_deadline_ unless it is armed
  void on_write_deadline();
  void fail();
  void stop_sending();  // out of the broadcast, nothing queued

  websocket::stream<WsTransport> ws_;
  std::shared_ptr<ServerState> state_;
  const std::shared_ptr<LiveSession> session_;  // held: its protocol refers to its runner
  std::unique_ptr<WsProtocol> protocol_;  // strand only
  const std::string subprotocol_;
  beast::flat_buffer buffer_;
  net::steady_timer write_deadline_;  // strand only, as the members below
  std::chrono::steady_clock::time_point write_started_{};  // of the write in flight
  bool deadline_armed_ = false;
  // Strand only.
  std::deque<WsFrame> control_;
  std::size_t control_bytes_ = 0;
  std::deque<WsFrame> stream_;
  struct StreamTick {
    std::size_t frames;  // of stream_ (front: the unsent ones)
    std::shared_ptr<const TickDelivery> delivery;
  };
  std::deque<StreamTick> stream_ticks_;  // oldest first
  std::deque<WsFrame> bulk_;  // shared frames (the memoized history): not counted in control_bytes_
  std::shared_ptr<const std::string> writing_;
  std::shared_ptr<const TickDelivery> writing_tick_;  // when writing_ is a tick's last frame
  bool open_ = false;
  bool closed_ = false;
};

}  // namespace hstsim::http
