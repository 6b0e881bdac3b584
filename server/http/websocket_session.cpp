#include "server/http/websocket_session.hpp"

#include <algorithm>

namespace hstsim::http {

WebSocketSession::WebSocketSession(tcp::socket&& socket, std::shared_ptr<ServerState> state, std::shared_ptr<LiveSession> session,
                                   std::unique_ptr<WsProtocol> protocol, std::string subprotocol)
    : ws_(std::move(socket)),
      state_(std::move(state)),
      session_(std::move(session)),
      protocol_(std::move(protocol)),
      subprotocol_(std::move(subprotocol)),
      write_deadline_(ws_.get_executor()) {
  ++state_->connections;
}

WebSocketSession::~WebSocketSession() {
  session_->leave(this);
  --state_->connections;
  if (open_) state_->metrics.ws_closed();
}

void WebSocketSession::run(bhttp::request<bhttp::string_body> upgrade) {
  // A modest send buffer: a frozen reader shows up as a blocked write within a few batches,
  // instead of hiding behind megabytes of kernel buffer.
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().set_option(net::socket_base::send_buffer_size(state_->limits.ws_send_buffer), ignored);
  // A Beast WebSocket has no timeouts unless set: handshake, idle with keep-alive pings.
  websocket::stream_base::timeout t{};
  t.handshake_timeout = kWsClosingTimeout;  // the opening and the closing handshake
  t.idle_timeout = std::chrono::seconds(state_->limits.ws_idle_timeout_s);
  t.keep_alive_pings = true;
  ws_.set_option(t);
  // Beast checks the limit at each frame header (its declared length plus what the message holds
  // already), so a frame declaring more is refused before any of its payload is waited for: a
  // client cannot hold the connection by trickling, or by never sending, what it declared. Beast
  // sends the 1009 itself; WsTransport's teardown then lets a client still writing finish, so
  // that the close frame reaches it.
  ws_.read_message_max(state_->limits.max_ws_message);
  ws_.set_option(websocket::stream_base::decorator([sub = subprotocol_](websocket::response_type& res) {
    res.set(bhttp::field::server, "hstsim");
    if (!sub.empty()) res.set(bhttp::field::sec_websocket_protocol, sub);
  }));
  auto self = shared_from_this();
  auto req = std::make_shared<bhttp::request<bhttp::string_body>>(std::move(upgrade));
  net::dispatch(ws_.get_executor(), [self, req] {
    self->ws_.async_accept(*req, [self, req](beast::error_code ec) { self->on_accept(ec); });
  });
}

void WebSocketSession::on_accept(beast::error_code ec) {
  if (ec) return;
  open_ = true;
  state_->metrics.ws_opened();
  session_->join(shared_from_this());
  WsOutput out;
  protocol_->open(weak_from_this(), out);
  flush(out);
  do_read();
}

void WebSocketSession::do_read() {
  ws_.async_read(buffer_, beast::bind_front_handler(&WebSocketSession::on_read, shared_from_this()));
}

void WebSocketSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    // Closed, timed out, a protocol error or an oversize message (Beast has sent 1002, 1007 or
    // 1009 and torn the connection down).
    fail();
    return;
  }
  const std::string data = beast::buffers_to_string(buffer_.data());
  buffer_.consume(buffer_.size());
  WsOutput out;
  protocol_->message(data, !ws_.got_text(), out);
  flush(out);
  do_read();
}

void WebSocketSession::send_control(WsFrame frame) {
  net::post(ws_.get_executor(), [self = shared_from_this(), frame = std::move(frame)]() mutable {
    self->queue_control(std::move(frame));
  });
}

void WebSocketSession::deliver(std::shared_ptr<const Broadcast> tick) {
  net::post(ws_.get_executor(), [self = shared_from_this(), tick = std::move(tick)] {
    if (self->closed_ || !self->open_) return;
    WsOutput out;
    self->protocol_->broadcast(*tick, out);
    self->flush(out, tick->delivery);
  });
}

void WebSocketSession::close() {
  net::post(ws_.get_executor(), [self = shared_from_this()] {
    if (self->closed_ || !self->open_) return;
    self->closed_ = true;
    self->ws_.async_close(websocket::close_code::going_away, [self](beast::error_code) {});
  });
}

void WebSocketSession::flush(WsOutput& out, std::shared_ptr<const TickDelivery> delivery) {
  for (WsFrame& f : out.control) queue_control(std::move(f));
  if (!closed_)
    for (WsFrame& f : out.bulk) bulk_.push_back(std::move(f));
  if (!out.stream.empty() && !closed_ && open_) {
    // A client behind by more than the depth loses its oldest unsent tick (what is left of it).
    if (stream_ticks_.size() >= std::max<std::size_t>(state_->limits.ws_stream_depth, 1)) {
      state_->metrics.ws_batch_dropped();
      stream_.erase(stream_.begin(), stream_.begin() + static_cast<std::ptrdiff_t>(stream_ticks_.front().frames));
      stream_ticks_.pop_front();
    }
    stream_ticks_.push_back({out.stream.size(), std::move(delivery)});
    stream_.insert(stream_.end(), std::make_move_iterator(out.stream.begin()), std::make_move_iterator(out.stream.end()));
  }
  do_write();
}

void WebSocketSession::queue_control(WsFrame frame) {
  if (closed_) return;
  if (control_bytes_ + frame.data->size() > state_->limits.max_control_bytes) {
    // It reads nothing: answers and events would pile up without bound.
    fail();
    return;
  }
  control_bytes_ += frame.data->size();
  control_.push_back(std::move(frame));
  do_write();
}

void WebSocketSession::do_write() {
  if (writing_ || closed_ || !open_) return;
  WsFrame next;
  if (!control_.empty()) {
    next = std::move(control_.front());
    control_.pop_front();
    control_bytes_ -= next.data->size();
  } else if (!stream_.empty()) {
    next = std::move(stream_.front());
    stream_.pop_front();
    if (--stream_ticks_.front().frames == 0) {
      writing_tick_ = std::move(stream_ticks_.front().delivery);
      stream_ticks_.pop_front();
    }
  } else if (!bulk_.empty()) {
    next = std::move(bulk_.front());
    bulk_.pop_front();
  } else {
    return;
  }
  writing_ = std::move(next.data);
  write_started_ = std::chrono::steady_clock::now();
  watch_write();
  ws_.binary(next.binary);
  ws_.async_write(net::buffer(*writing_), beast::bind_front_handler(&WebSocketSession::on_write, shared_from_this()));
}

void WebSocketSession::watch_write() {
  if (deadline_armed_) return;
  deadline_armed_ = true;
  write_deadline_.expires_at(write_started_ + std::chrono::seconds(state_->limits.ws_write_timeout_s));
  // Weak: a connection that is gone needs no deadline (its timer's end cancels the wait).
  write_deadline_.async_wait([weak = weak_from_this()](beast::error_code ec) {
    if (ec) return;
    if (auto self = weak.lock()) self->on_write_deadline();
  });
}

void WebSocketSession::on_write_deadline() {
  deadline_armed_ = false;
  if (!writing_) return;  // the next write arms it again
  if (std::chrono::steady_clock::now() - write_started_ >= std::chrono::seconds(state_->limits.ws_write_timeout_s)) {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);  // stuck: cut it
    return;
  }
  watch_write();  // a later write is in flight: its own deadline
}

void WebSocketSession::on_write(beast::error_code ec, std::size_t) {
  writing_.reset();
  writing_tick_.reset();  // its batch has left (or never will: the connection failed)
  if (ec) {
    fail();
    return;
  }
  do_write();
}

void WebSocketSession::fail() {
  if (!closed_) {
    closed_ = true;
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }
  stop_sending();
}

void WebSocketSession::stop_sending() {
  session_->leave(this);
  control_.clear();
  control_bytes_ = 0;
  stream_.clear();
  stream_ticks_.clear();
  bulk_.clear();
}

}  // namespace hstsim::http
