#include "test_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <cctype>

namespace hstsim::testing_client {

namespace beast = boost::beast;
namespace bhttp = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
}  // namespace

Reply request(int port, const std::string& method, const std::string& target, const std::string& body,
              const std::map<std::string, std::string>& headers) {
  Reply reply;
  try {
    net::io_context ioc;
    beast::tcp_stream stream(ioc);
    stream.expires_after(std::chrono::seconds(60));  // sanitizer builds answer long step commands slowly
    stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
    bhttp::request<bhttp::string_body> req{bhttp::string_to_verb(method), target, 11};
    req.set(bhttp::field::host, "127.0.0.1:" + std::to_string(port));
    if (!body.empty()) req.set(bhttp::field::content_type, "application/json");
    for (const auto& [k, v] : headers) req.set(k, v);
    if (req.method() == bhttp::verb::unknown) req.method_string(method);
    req.body() = body;
    req.prepare_payload();
    beast::error_code ec;
    bhttp::async_write(stream, req, [&](beast::error_code e, std::size_t) { ec = e; });
    ioc.run();
    ioc.restart();
    // A server may answer and close before taking the whole body (413): read the answer anyway.
    beast::flat_buffer buf;
    bhttp::response_parser<bhttp::string_body> parser;
    parser.body_limit(64 * 1024 * 1024);
    parser.skip(method == "HEAD");
    bhttp::async_read(stream, buf, parser, [&](beast::error_code e, std::size_t) { ec = e; });
    ioc.run();
    if (ec) return reply;
    const auto& res = parser.get();
    reply.status = res.result_int();
    reply.body = res.body();
    for (const auto& f : res) reply.headers[lower(std::string(f.name_string()))] = std::string(f.value());
  } catch (const std::exception&) {
  }
  return reply;
}

std::string raw_exchange(int port, const std::string& bytes, std::chrono::milliseconds timeout) {
  net::io_context ioc;
  tcp::socket sock(ioc);
  beast::error_code ec;
  sock.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)), ec);
  if (ec) return {};
  net::write(sock, net::buffer(bytes), ec);
  std::string out;
  char buf[4096];
  std::function<void()> read_more = [&] {
    sock.async_read_some(net::buffer(buf), [&](beast::error_code e, std::size_t n) {
      out.append(buf, n);
      if (!e) read_more();
    });
  };
  read_more();
  ioc.run_for(timeout);
  return out;
}

struct WsClient::Impl {
  net::io_context ioc;
  websocket::stream<beast::tcp_stream> ws{ioc};
  beast::flat_buffer buffer;
  bool connected = false;
  int refusal = 0;
  int close_code = 0;
  bool binary = false;      // the last message was a binary frame
  std::string subprotocol;  // the server's Sec-WebSocket-Protocol answer
};

WsClient::WsClient(int port, const std::string& target, const std::map<std::string, std::string>& headers,
                   int receive_buffer)
    : impl_(std::make_unique<Impl>()) {
  try {
    if (receive_buffer > 0) {
      tcp::socket& s = beast::get_lowest_layer(impl_->ws).socket();
      s.open(tcp::v4());
      s.set_option(net::socket_base::receive_buffer_size(receive_buffer));
    }
    beast::get_lowest_layer(impl_->ws).connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
    impl_->ws.set_option(websocket::stream_base::decorator([headers](websocket::request_type& req) {
      for (const auto& [k, v] : headers) req.set(k, v);
    }));
    impl_->ws.read_message_max(64 * 1024 * 1024);
    websocket::response_type res;
    beast::error_code ec;
    impl_->ws.handshake(res, "127.0.0.1:" + std::to_string(port), target, ec);
    if (ec) {
      impl_->refusal = res.result_int();
      return;
    }
    impl_->connected = true;
    impl_->subprotocol = std::string(res[beast::http::field::sec_websocket_protocol]);
  } catch (const std::exception&) {
  }
}

WsClient::~WsClient() {
  if (impl_->connected) {
    beast::error_code ignored;
    beast::get_lowest_layer(impl_->ws).socket().close(ignored);
  }
}

bool WsClient::connected() const { return impl_->connected; }
int WsClient::refusal_status() const { return impl_->refusal; }
int WsClient::close_code() const { return impl_->close_code; }
bool WsClient::last_binary() const { return impl_->binary; }
std::string WsClient::subprotocol() const { return impl_->subprotocol; }

void WsClient::send(const std::string& text) {
  impl_->ws.text(true);
  beast::error_code ec;
  impl_->ws.write(net::buffer(text), ec);
}

void WsClient::send_binary(const std::string& bytes) {
  impl_->ws.binary(true);
  beast::error_code ec;
  impl_->ws.write(net::buffer(bytes), ec);
}

std::optional<std::string> WsClient::recv(std::chrono::milliseconds timeout) {
  if (!impl_->connected) return std::nullopt;
  bool done = false;
  beast::error_code ec;
  impl_->ws.async_read(impl_->buffer, [&](beast::error_code e, std::size_t) {
    ec = e;
    done = true;
  });
  impl_->ioc.restart();
  impl_->ioc.run_for(timeout);
  if (!done) {
    // Time is up: cancel and let the handler run, keeping the stream usable for nothing else.
    beast::get_lowest_layer(impl_->ws).socket().cancel();
    impl_->ioc.restart();
    impl_->ioc.run();
    impl_->connected = false;
    return std::nullopt;
  }
  if (ec) {
    impl_->close_code = impl_->ws.reason().code;
    impl_->connected = false;
    return std::nullopt;
  }
  impl_->binary = impl_->ws.got_binary();
  std::string s = beast::buffers_to_string(impl_->buffer.data());
  impl_->buffer.consume(impl_->buffer.size());
  return s;
}

}  // namespace hstsim::testing_client
