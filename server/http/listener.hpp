#pragma once
// Accepts TCP connections and starts an HttpSession on a strand of its own for each, up to the
// connection cap (beyond it, new connections are closed at once).

#include <memory>

#include "server/http/beast.hpp"
#include "server/http/server_state.hpp"

namespace hstsim::http {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  /// Binds and listens; throws boost::system::system_error naming the address on failure.
  Listener(net::io_context& ioc, tcp::endpoint endpoint, std::shared_ptr<ServerState> state);
  void run();
  void stop();
  unsigned short port() const;

 private:
  void do_accept();
  void on_accept(beast::error_code ec, tcp::socket socket);

  net::io_context& ioc_;
  tcp::acceptor acceptor_;
  std::shared_ptr<ServerState> state_;
};

}  // namespace hstsim::http
