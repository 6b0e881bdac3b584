#include "server/http/http_session.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <sstream>
#include <thread>
#include <utility>

#include "server/codec/api_codec.hpp"
#include "server/codec/columns_frame.hpp"
#include "server/codec/foxglove_codec.hpp"
#include "server/codec/subprotocols.hpp"
#include "server/http/api_context.hpp"
#include "server/http/dashboard_protocol.hpp"
#include "server/http/foxglove_protocol.hpp"
#include "server/http/websocket_session.hpp"

namespace hstsim::http {

namespace {

// Headers every answer carries, set once per connection: Beast allocates and indexes each field
// it is given, and these never change. An answer may still override one for itself.
constexpr std::pair<std::string_view, std::string_view> kEveryAnswer[] = {
    {"Server", "hstsim"},
    {"X-Content-Type-Options", "nosniff"},
    {"Referrer-Policy", "no-referrer"},
    {"X-Frame-Options", "DENY"},
    {"Content-Security-Policy",
     "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; connect-src 'self'"},
};

using Response = bhttp::response<bhttp::span_body<const char>>;

/// What each answer sets of its own: one rule for the connection's response and for an answer
/// framed once for every connection (FramedAnswer). `res` carries kEveryAnswer already.
void set_answer(Response& res, const HttpResponse& answer, unsigned version, bool close, bool head) {
  res.result(static_cast<bhttp::status>(answer.status));
  res.version(version);
  res.set(bhttp::field::content_type, answer.content_type);
  for (const auto& [name, value] : answer.headers)
    if (!(name == "Connection" && value == "close")) res.set(name, value);
  res.keep_alive(!close);
  const std::string_view body = answer.body_view();
  if (!head) res.body() = {body.data(), body.size()};
  res.prepare_payload();
  if (head) res.content_length(body.size());
}

/// The whole answer as Beast writes it to a keep-alive HTTP/1.1 GET.
std::string framed_whole(const HttpResponse& answer) {
  Response res;
  for (const auto& [name, value] : kEveryAnswer) res.set(name, value);
  set_answer(res, answer, 11, false, false);
  std::ostringstream out;
  out << res;
  return std::move(out).str();
}

}  // namespace

HttpSession::HttpSession(tcp::socket&& socket, std::shared_ptr<ServerState> state)
    : socket_(std::move(socket)), state_(std::move(state)) {
  ++state_->connections;
  for (const auto& [name, value] : kEveryAnswer) res_.set(name, value);
}

HttpSession::~HttpSession() { --state_->connections; }

void HttpSession::run() {
  net::dispatch(socket_.get_executor(), beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
}

void HttpSession::do_read() {
  parser_.emplace();
  parser_->body_limit(state_->limits.max_body);
  parser_->header_limit(16 * 1024);
  // The whole request (headers and body) must arrive in time: a slow or half-open client is cut.
  deadline_.expires_after(std::chrono::seconds(state_->limits.read_timeout_s), *this);
  bhttp::async_read(socket_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::reject(bhttp::status status, const std::string& field, const std::string& message) {
  HttpResponse r{static_cast<int>(status), "application/json", codec::error_json(field, message).dump(), {}};
  r.headers.emplace_back("Connection", "close");
  route_ = "rejected";
  send(std::move(r));
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  // The client closed, or the deadline closed the socket under the read.
  if (ec == bhttp::error::end_of_stream || ec == net::error::operation_aborted || !socket_.is_open()) {
    beast::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_send, ignored);
    return;
  }
  started_ = std::chrono::steady_clock::now();
  deadline_.suspend();  // until the answer is written: the client waits for us now
  if (ec == bhttp::error::body_limit) return reject(bhttp::status::payload_too_large, "", "body larger than 1 MiB");
  if (ec == bhttp::error::header_limit) return reject(bhttp::status::request_header_fields_too_large, "", "headers too large");
  if (ec) return reject(bhttp::status::bad_request, "", "malformed HTTP request");
  req_ = parser_->release();
  handle();
}

void HttpSession::handle() {
  // A client sends the same Host on every request of a connection, and the guard's answer for a
  // header never changes: checked once per connection, not once per request.
  const std::string_view host = req_[bhttp::field::host];
  if (host != allowed_host_ || allowed_host_.empty()) {
    if (!state_->guard.host_allowed(std::string(host)))
      return reject(bhttp::status::forbidden, "Host", "this server does not answer to that host name");
    allowed_host_ = host;
  }

  // The connection's own request, refilled: its strings and header list keep their storage from
  // one request to the next. Nothing holds it past handle(): a handler takes what it keeps.
  HttpRequest& r = request_;
  const auto method = req_.method_string();
  const auto target = req_.target();
  r.method.assign(method.data(), method.size());
  r.target.assign(target.data(), target.size());
  r.headers.clear();
  r.body.clear();
  if (!parse_target(r.target, r.path, r.query)) return reject(bhttp::status::bad_request, "", "malformed request target");
  r.headers.reserve(static_cast<std::size_t>(std::distance(req_.begin(), req_.end())));
  for (const auto& f : req_) r.add_header(f.name_string(), f.value());
  if (std::optional<HttpResponse> outside = state_->base_path.enter(r)) {
    route_ = "outside base path";
    return send(std::move(*outside));
  }
  Api::Entered entered = state_->api.enter_session(r);
  if (entered.refusal) {
    route_ = "unknown session";
    return send(std::move(*entered.refusal));
  }
  const std::shared_ptr<LiveSession>& session = entered.session;

  if (r.path == "/ws" || r.path == "/foxglove") {
    // The same rules for both: Host above, then Origin and token. A client offering a Foxglove
    // subprotocol gets Foxglove's protocol on either path; /foxglove requires one. On /ws, a
    // client offering hstsim.binary.v1 gets the dashboard's stream in the compact encoding.
    const std::string_view offered = req_[bhttp::field::sec_websocket_protocol];
    std::string subprotocol = codec::foxglove::pick_subprotocol(offered);
    const bool foxglove = !subprotocol.empty();
    static constexpr std::string_view kDashboard[] = {codec::kBinarySubprotocol};
    if (!foxglove && r.path == "/ws") subprotocol = codec::pick_subprotocol(offered, kDashboard);
    const StreamEncoding encoding = subprotocol.empty() ? StreamEncoding::json : StreamEncoding::binary;
    route_ = foxglove ? "GET /foxglove" : "GET /ws";
    if (!websocket::is_upgrade(req_)) return reject(bhttp::status::bad_request, "Upgrade", r.path + " speaks WebSocket only");
    if (r.path == "/foxglove" && !foxglove)
      return reject(bhttp::status::bad_request, "Sec-WebSocket-Protocol",
                    "/foxglove speaks the Foxglove WebSocket protocol: offer foxglove.sdk.v1 or foxglove.websocket.v1");
    if (!session) return reject(bhttp::status::not_found, "session", "this server has no root session: create one with POST /api/sessions");
    if (!state_->guard.origin_allowed(r))
      return reject(bhttp::status::forbidden, "Origin", "WebSocket connections from other origins are not allowed");
    const SessionAccess access = session_access(state_->guard, r, *session, true);
    if (access.right == SessionAccess::Right::refused)
      return reject(access.status == 401 ? bhttp::status::unauthorized : bhttp::status::forbidden, "token", access.message);
    const bool can_steer = access.right == SessionAccess::Right::steer;
    session->touch();
    state_->metrics.request(route_, 101, 0.0);
    std::unique_ptr<WsProtocol> protocol;
    if (foxglove) protocol = std::make_unique<FoxgloveProtocol>(session->runner(), session->foxglove_id(), can_steer);
    else protocol = std::make_unique<DashboardProtocol>(session->runner(), session->histories, session->binary_histories, encoding,
                                                   &state_->api.lines(), can_steer, &state_->api.plugins());
    std::make_shared<WebSocketSession>(std::move(socket_), state_, session, std::move(protocol), subprotocol)->run(std::move(req_));
    return;
  }

  const Api::Routed routed = Api::route(r);
  route_ = routed.label;
  r.body = std::move(req_.body());
  auto self = shared_from_this();
  handling_.store(std::this_thread::get_id());
  struct Handled {
    std::atomic<std::thread::id>& id;
    ~Handled() { id.store(std::thread::id()); }
  } handled{handling_};
  state_->api.handle(r, routed, session, [self](HttpResponse response) {
    // A handler answering at once, inside handle() on this thread, sends straight away: dispatch
    // would do the same, after type-erasing the call and moving the answer twice more.
    if (self->handling_.load() == std::this_thread::get_id()) return self->send(std::move(response));
    // The answer may come from the simulation or render thread: back onto this session's strand.
    net::dispatch(self->socket_.get_executor(),
                  [self, response = std::move(response)]() mutable { self->send(std::move(response)); });
  });
  std::string().swap(r.body);  // a large body is not kept until the next request
}

void HttpSession::send(HttpResponse response) {
  answer_ = std::move(response);
  bool close = !req_.keep_alive() || state_->stopping.load();
  for (const auto& [name, value] : answer_.headers) close |= name == "Connection" && value == "close";
  const bool head = req_.method() == bhttp::verb::head;
  // One reading of the clock for the latency and the write's deadline.
  const auto now = std::chrono::steady_clock::now();
  const std::string_view route = route_.empty() ? "unknown" : route_;
  if (route != series_route_ || answer_.status != series_status_ || !series_.requests) {
    series_ = state_->metrics.series(route, answer_.status);
    series_route_ = route;
    series_status_ = answer_.status;
  }
  ServerMetrics::request(series_, std::chrono::duration<double>(now - started_).count());
  deadline_.expires_after(std::chrono::seconds(state_->limits.read_timeout_s), *this, now);
  if (answer_.framed && answer_.shared_body && answer_.headers.empty() && !close && !head && req_.version() == 11) {
    // The common poll (GET /api/state): the answer framed once per body, written as one buffer.
    framed_ = answer_.framed->get([this] { return framed_whole(answer_); });
    net::async_write(socket_, net::buffer(*framed_), beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), false));
    return;
  }
  set_answer(res_, answer_, req_.version(), close, head);
  bhttp::async_write(socket_, res_, beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), close));
}

void HttpSession::forget_answer() {
  // This answer's own headers go; one that replaced a header of every answer's gets it back.
  for (const auto& [name, value] : answer_.headers) {
    res_.erase(name);
    for (const auto& [every, every_value] : kEveryAnswer)
      if (beast::iequals(name, every)) res_.set(every, every_value);
  }
  res_.body() = {};
  answer_ = {};
  framed_.reset();
}

void HttpSession::on_write(bool close, beast::error_code ec, std::size_t) {
  forget_answer();
  if (ec) return;
  if (close) {
    beast::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_send, ignored);
    // A lingering close: closing with unread input (the rest of an over-long body) would make
    // the kernel send a reset that can destroy the answer before the client reads it. Read and
    // discard until the client closes or 2 s pass.
    deadline_.expires_after(std::chrono::seconds(2), *this);
    drain();
    return;
  }
  do_read();
}

void HttpSession::drain() {
  auto scratch = std::make_shared<std::array<char, 4096>>();
  socket_.async_read_some(net::buffer(*scratch), [self = shared_from_this(), scratch](beast::error_code ec, std::size_t) {
    if (!ec) self->drain();
  });
}

}  // namespace hstsim::http
