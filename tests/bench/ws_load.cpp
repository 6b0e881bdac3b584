// WebSocket fan-out load generator for tests/bench/server_load.sh: N clients on /ws that read
// everything, measuring batches delivered and delivery latency (now - the batch's "wall" stamp;
// loopback only, same clock). Usage: ws_load PORT CLIENTS SECONDS

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct Client : std::enable_shared_from_this<Client> {
  explicit Client(net::io_context& ioc) : ws(net::make_strand(ioc)) {}
  websocket::stream<beast::tcp_stream> ws;
  beast::flat_buffer buf;
  std::vector<float> latencies;  // ms
  std::uint64_t batches = 0, bytes = 0, other = 0;
  bool failed = false, measuring = false;

  void start(int port) {
    auto self = shared_from_this();
    beast::get_lowest_layer(ws).async_connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)),
                                              [self, port](beast::error_code ec) {
                                                if (ec) return void(self->failed = true);
                                                self->ws.read_message_max(64 << 20);
                                                self->ws.async_handshake("127.0.0.1:" + std::to_string(port), "/ws",
                                                                         [self](beast::error_code e) {
                                                                           if (e) return void(self->failed = true);
                                                                           self->read();
                                                                         });
                                              });
  }
  void read() {
    ws.async_read(buf, [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      if (ec) return void(self->failed = true);
      if (self->measuring) {
        self->bytes += n;
        const auto data = self->buf.cdata();
        const std::string_view text(static_cast<const char*>(data.data()), std::min<std::size_t>(data.size(), 200));
        if (text.find("\"type\":\"samples\"") != std::string_view::npos) {
          ++self->batches;
          const auto w = text.find("\"wall\":");
          if (w != std::string_view::npos) self->latencies.push_back(static_cast<float>(now_ms() - std::atof(text.data() + w + 7)));
        } else {
          ++self->other;
        }
      }
      self->buf.consume(self->buf.size());
      self->read();
    });
  }
};

double percentile(std::vector<float> v, double p) {
  if (v.empty()) return 0.0;
  const std::size_t k = static_cast<std::size_t>(p * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: ws_load PORT CLIENTS SECONDS\n");
    return 2;
  }
  const int port = std::atoi(argv[1]), n = std::atoi(argv[2]);
  const double seconds = std::atof(argv[3]);
  net::io_context ioc;
  std::vector<std::shared_ptr<Client>> clients;
  for (int i = 0; i < n; ++i) {
    clients.push_back(std::make_shared<Client>(ioc));
    clients.back()->start(port);
  }
  // Two threads: one client thread cannot parse 200 x 30 messages per second and would measure
  // its own queueing instead of the server's latency.
  std::thread io([&] { ioc.run(); });
  std::thread io2([&] { ioc.run(); });
  std::this_thread::sleep_for(std::chrono::seconds(2));  // connect, hello and history
  for (auto& c : clients) net::post(c->ws.get_executor(), [c] { c->measuring = true; });
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  for (auto& c : clients) net::post(c->ws.get_executor(), [c] { c->measuring = false; });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ioc.stop();
  io.join();
  io2.join();

  std::vector<float> all;
  std::vector<double> rates;
  std::uint64_t batches = 0, bytes = 0;
  int failed = 0;
  for (auto& c : clients) {
    failed += c->failed;
    batches += c->batches;
    bytes += c->bytes;
    rates.push_back(c->batches / wall);
    all.insert(all.end(), c->latencies.begin(), c->latencies.end());
  }
  std::sort(rates.begin(), rates.end());
  std::printf("clients %d (failed %d) over %.1f s: %.0f batches/s delivered in all, per client min %.1f median %.1f /s, "
              "%.1f MB/s, latency p50 %.1f ms p99 %.1f ms max %.1f ms\n",
              n, failed, wall, batches / wall, rates.front(), rates[rates.size() / 2], bytes / wall / 1e6, percentile(all, 0.5),
              percentile(all, 0.99), all.empty() ? 0.0 : *std::max_element(all.begin(), all.end()));
  return failed ? 1 : 0;
}
