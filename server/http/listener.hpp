#pragma once
// Accepts TCP connections and starts an HttpSession for each, up to the connection cap (beyond
// it, new connections are closed at once). With several I/O threads each session has a strand of
// its own; with one (the default) the thread itself orders every handler, and a strand would only
// add a type-erased executor's copies to every operation (several % of a REST request's CPU).

#include <memory>

#include "server/http/beast.hpp"
#include "server/http/server_state.hpp"

namespace hstsim::http {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  /// Binds and listens; throws boost::system::system_error naming the address on failure.
  Listener(net::io_context& ioc, tcp::endpoint endpoint, std::shared_ptr<ServerState> state, bool strands);
  void run();
  void stop();
  unsigned short port() const;

 private:
  void do_accept();
  void on_accept(beast::error_code ec, tcp::socket socket);

  /// The executor of a new session: a strand of its own, or the single I/O thread's context.
  net::any_io_executor session_executor();

  net::io_context& ioc_;
  const bool strands_;
  tcp::acceptor acceptor_;
  std::shared_ptr<ServerState> state_;
};

}  // namespace hstsim::http
