#include "server/http/websocket_session.hpp"

#include <nlohmann/json.hpp>

#include "hstsim_version.hpp"
#include "server/codec/api_codec.hpp"

namespace hstsim::http {

using nlohmann::json;

WebSocketSession::WebSocketSession(tcp::socket&& socket, std::shared_ptr<ServerState> state)
    : ws_(std::move(socket)), state_(std::move(state)), write_deadline_(ws_.get_executor()) {
  ++state_->connections;
}

WebSocketSession::~WebSocketSession() {
  state_->leave(this);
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
  t.handshake_timeout = std::chrono::seconds(10);
  t.idle_timeout = std::chrono::seconds(state_->limits.ws_idle_timeout_s);
  t.keep_alive_pings = true;
  ws_.set_option(t);
  ws_.read_message_max(state_->limits.max_ws_message);
  ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) { res.set(bhttp::field::server, "hstsim"); }));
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
  state_->join(shared_from_this());
  // A late joiner gets the state and the recent history first, then the live batches.
  if (auto snap = state_->runner.latest()) {
    json hello = {{"type", "hello"}, {"version", kVersion}, {"state", codec::state_to_json(*snap)},
                  {"last_event", state_->runner.last_event_seq()}};
    queue_control(std::make_shared<const std::string>(hello.dump()));
    const double t1 = snap->t;
    const runtime::HistoryColumns h = state_->runner.history(t1 - 600.0, t1, 6000);
    queue_control(std::make_shared<const std::string>(codec::history_message(h)));
  }
  do_read();
}

void WebSocketSession::do_read() {
  ws_.async_read(buffer_, beast::bind_front_handler(&WebSocketSession::on_read, shared_from_this()));
}

void WebSocketSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    // Closed, timed out, a protocol error or an oversize message (Beast answers 1009/1002 itself).
    fail();
    return;
  }
  if (!ws_.got_text()) {
    buffer_.consume(buffer_.size());
    queue_control(std::make_shared<const std::string>(
        codec::ws_error_message(nullptr, "", codec::error_json("", "send JSON text frames")).dump()));
    return do_read();
  }
  const std::string text = beast::buffers_to_string(buffer_.data());
  buffer_.consume(buffer_.size());
  handle_message(text);
  do_read();
}

void WebSocketSession::handle_message(const std::string& text) {
  json id = nullptr;
  auto answer_error = [&](json body) {
    queue_control(std::make_shared<const std::string>(codec::ws_error_message(id, "", std::move(body)).dump()));
  };
  try {
    const json msg = codec::parse_json(text);
    auto snap = state_->runner.latest();
    codec::WsCommand cmd = codec::ws_command_from_json(msg, id, snap->controller);
    std::weak_ptr<WebSocketSession> weak = shared_from_this();
    runtime::SimRunner* runner = &state_->runner;
    const std::string op = cmd.op;
    const json cid = cmd.id;
    const bool queued = state_->runner.submit(std::move(cmd.command), [weak, runner, op, cid](const runtime::CommandResult& r) {
      auto self = weak.lock();
      if (!self) return;
      json a;
      if (r.ok) {
        a = {{"type", "ack"}, {"id", cid}, {"op", op}, {"t", r.t}, {"seq", r.seq}};
        if (r.fault_id) a["fault_id"] = r.fault_id;
        if (op == "gains")
          if (auto s = runner->latest()) a["gains"] = codec::gains_to_json(s->controller, s->bounds);
      } else {
        a = codec::ws_error_message(cid, op, codec::error_json(r.error));
      }
      self->send_control(std::make_shared<const std::string>(a.dump()));
    });
    if (!queued) answer_error(codec::error_json("", "the command queue is full; retry shortly"));
  } catch (const codec::CodecError& e) {
    answer_error(codec::error_json(e.errors()));
  }
}

void WebSocketSession::send_control(std::shared_ptr<const std::string> message) {
  net::post(ws_.get_executor(), [self = shared_from_this(), message = std::move(message)]() mutable {
    self->queue_control(std::move(message));
  });
}

void WebSocketSession::send_batch(std::shared_ptr<const std::string> message) {
  net::post(ws_.get_executor(), [self = shared_from_this(), message = std::move(message)]() mutable {
    self->queue_batch(std::move(message));
  });
}

void WebSocketSession::close() {
  net::post(ws_.get_executor(), [self = shared_from_this()] {
    if (self->closed_ || !self->open_) return;
    self->closed_ = true;
    self->ws_.async_close(websocket::close_code::going_away, [self](beast::error_code) {});
  });
}

void WebSocketSession::queue_control(std::shared_ptr<const std::string> message) {
  if (closed_) return;
  if (control_bytes_ + message->size() > state_->limits.max_control_bytes) {
    // It reads nothing: answers and events would pile up without bound.
    fail();
    return;
  }
  control_bytes_ += message->size();
  control_.push_back(std::move(message));
  do_write();
}

void WebSocketSession::queue_batch(std::shared_ptr<const std::string> message) {
  if (closed_ || !open_) return;
  if (batch_) state_->metrics.ws_batch_dropped();  // the unsent one is replaced by the newer
  batch_ = std::move(message);
  do_write();
}

void WebSocketSession::do_write() {
  if (writing_ || closed_ || !open_) return;
  if (!control_.empty()) {
    writing_ = std::move(control_.front());
    control_.pop_front();
    control_bytes_ -= writing_->size();
  } else if (batch_) {
    writing_ = std::move(batch_);
    batch_.reset();
  } else {
    return;
  }
  write_deadline_.expires_after(std::chrono::seconds(state_->limits.ws_write_timeout_s));
  write_deadline_.async_wait([weak = std::weak_ptr<WebSocketSession>(shared_from_this())](beast::error_code ec) {
    if (ec) return;  // cancelled: the write finished
    if (auto self = weak.lock()) {
      beast::error_code ignored;
      beast::get_lowest_layer(self->ws_).socket().close(ignored);  // stuck: cut it
    }
  });
  ws_.text(true);
  ws_.async_write(net::buffer(*writing_), beast::bind_front_handler(&WebSocketSession::on_write, shared_from_this()));
}

void WebSocketSession::on_write(beast::error_code ec, std::size_t) {
  write_deadline_.cancel();
  writing_.reset();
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
  state_->leave(this);
  control_.clear();
  control_bytes_ = 0;
  batch_.reset();
}

}  // namespace hstsim::http
