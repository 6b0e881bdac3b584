#pragma once
// One TCP connection speaking HTTP/1.1: reads a request (size and time limited), checks the Host
// header, hands WebSocket upgrades of /ws to a WebSocketSession and everything else to the Api,
// and writes the answer. One request at a time; the session lives as long as an operation holds
// its shared_from_this(), and other threads reach it only through its strand.

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include <boost/beast/http/span_body.hpp>

#include "server/http/beast.hpp"
#include "server/http/connection_deadline.hpp"
#include "server/http/server_state.hpp"

namespace hstsim::http {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, std::shared_ptr<ServerState> state);
  ~HttpSession();
  void run();

 private:
  void do_read();
  void on_read(beast::error_code ec, std::size_t bytes);
  void handle();
  void send(HttpResponse response);
  void on_write(bool close, beast::error_code ec, std::size_t bytes);
  void forget_answer();
  void drain();
  void reject(bhttp::status status, const std::string& field, const std::string& message);

  tcp::socket socket_;
  ConnectionDeadline deadline_{socket_.get_executor(), socket_};
  beast::flat_buffer buffer_;
  std::shared_ptr<ServerState> state_;
  std::optional<bhttp::request_parser<bhttp::string_body>> parser_;
  bhttp::request<bhttp::string_body> req_;
  HttpRequest request_;  // req_ as the Api sees it, refilled for every request (handle())
  // The answer being written: res_'s body is a view of answer_'s (its own string or the shared
  // one), so neither is copied; both live until the write completes. res_ lives as long as the
  // connection: the headers every answer carries are set once, the rest per answer.
  HttpResponse answer_;
  bhttp::response<bhttp::span_body<const char>> res_;
  std::shared_ptr<const std::string> framed_;  // or the whole answer, framed once (FramedAnswer)
  std::string_view route_;  // a label of the route table's, or a literal
  // The thread running handle() while it calls the Api (none otherwise): an answer given on it
  // then is given inside handle(), on the session's executor. Read by whichever thread answers.
  std::atomic<std::thread::id> handling_{};
  std::string allowed_host_;  // the last Host header the guard allowed on this connection
  // The metrics series of the last answer (a route and a status), kept for the next one.
  std::string_view series_route_;
  int series_status_ = 0;
  ServerMetrics::RouteSeries series_;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace hstsim::http
