#pragma once
// One dashboard or script on /ws. It gets a hello with the state and the recent history, then the
// live stream; it sends commands and gets ack/error answers. Outgoing traffic has two lanes:
// control messages (answers, events) in a bounded queue, and sample batches in a single slot
// where a newer batch replaces an unsent one, so a slow client loses old batches but never
// stalls the simulation or the others. One write in flight; a write that does not finish within
// the write timeout, or more than 4 MiB of unsent answers and events, cuts the client.

#include <deque>
#include <memory>
#include <string>

#include "server/http/beast.hpp"
#include "server/http/server_state.hpp"

namespace hstsim::http {

class WebSocketSession : public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(tcp::socket&& socket, std::shared_ptr<ServerState> state);
  ~WebSocketSession();

  void run(bhttp::request<bhttp::string_body> upgrade);

  // Any thread: they post onto the session's strand.
  void send_control(std::shared_ptr<const std::string> message);
  void send_batch(std::shared_ptr<const std::string> message);
  void close();

 private:
  void on_accept(beast::error_code ec);
  void do_read();
  void on_read(beast::error_code ec, std::size_t bytes);
  void handle_message(const std::string& text);
  void queue_control(std::shared_ptr<const std::string> message);
  void queue_batch(std::shared_ptr<const std::string> message);
  void do_write();
  void on_write(beast::error_code ec, std::size_t bytes);
  void fail();

  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<ServerState> state_;
  beast::flat_buffer buffer_;
  net::steady_timer write_deadline_;
  // Strand only.
  std::deque<std::shared_ptr<const std::string>> control_;
  std::size_t control_bytes_ = 0;
  std::shared_ptr<const std::string> batch_;
  std::shared_ptr<const std::string> writing_;
  bool open_ = false;
  bool closed_ = false;
};

}  // namespace hstsim::http
