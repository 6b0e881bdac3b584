#include "server/http/listener.hpp"

#include "server/http/http_session.hpp"

namespace hstsim::http {

Listener::Listener(net::io_context& ioc, tcp::endpoint endpoint, std::shared_ptr<ServerState> state, bool strands)
    : ioc_(ioc), strands_(strands), acceptor_(session_executor()), state_(std::move(state)) {
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(net::socket_base::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(net::socket_base::max_listen_connections);
}

unsigned short Listener::port() const { return acceptor_.local_endpoint().port(); }

void Listener::run() { do_accept(); }

void Listener::stop() {
  net::post(acceptor_.get_executor(), [self = shared_from_this()] {
    beast::error_code ignored;
    self->acceptor_.close(ignored);
  });
}

net::any_io_executor Listener::session_executor() {
  if (strands_) return net::make_strand(ioc_);
  return ioc_.get_executor();
}

void Listener::do_accept() {
  acceptor_.async_accept(session_executor(), beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
}

void Listener::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;
  if (!ec) {
    if (state_->connections.load() >= state_->limits.max_connections || state_->stopping) {
      beast::error_code ignored;
      socket.close(ignored);
    } else {
      // Small answers and stream batches go out at once: Nagle's algorithm against the peer's
      // delayed ACK would hold a batch's last segment for up to 40 ms.
      beast::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);
      std::make_shared<HttpSession>(std::move(socket), state_)->run();
    }
  }
  do_accept();
}

}  // namespace hstsim::http
