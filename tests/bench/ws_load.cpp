// WebSocket fan-out load generator for tests/bench/server_load.sh: N clients on /ws that read
// everything. Two phases, reported apart, because they answer different questions:
//   connect storm  all N connect at once; per client: time to its history, to its first live
//                  batch, and to its full rate (the first 1 s window with at least 90 % of the
//                  server's batch rate, which server_load.sh passes; 30/s by default);
//   steady state   once every client is at full rate (or the storm's time limit is over), plus
//                  1 s: batches per second per client, the gaps between a client's consecutive
//                  batches, delivery latency (now - the batch's "wall" stamp: loopback only, same
//                  clock) and the batches lost (gaps in the server's "seq").
// Which side makes a long gap: the gaps between consecutive batches' "wall" stamps are the
// server's ticks as it made them (its tick timer's lateness), and the client's own lateness is a
// probe timer on its threads (every 5 ms: how late its handler ran, i.e. how long a batch already
// in the kernel can wait for the client to read it). The server's side of the delivery is its
// hstsim_ws_tick_delivery_seconds histogram: ws_fanout.sh scrapes it when this program prints
// "steady state begins" and "steady state ends".
// ENCODING json (the default stream) or binary (offers hstsim.binary.v1: the compact encoding,
// its history in parts behind the live batches; the history counts as arrived with its last part).
// Usage: ws_load PORT CLIENTS SECONDS [STORM_LIMIT_S=30] [FULL_RATE=30] [ENCODING=json]
// With WS_LOAD_TARGETS=FILE (one path a line, e.g. /s/ID/ws), client i opens line i mod their
// count instead of /ws: one viewer per session (tests/bench/sessions_bench.py).

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

double unix_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// What one client saw; written on its strand, read by main only after the io threads stopped
/// (phase switches are posted to the strand).
struct Client : std::enable_shared_from_this<Client> {
  Client(net::io_context& ioc, Clock::time_point start, int rate, bool compact, std::string path)
      : ws(net::make_strand(ioc)), t0(start), full_rate(rate), binary(compact), target(std::move(path)) {}
  websocket::stream<beast::tcp_stream> ws;
  beast::flat_buffer buf;
  const Clock::time_point t0;  // when the storm began
  const int full_rate;
  const bool binary;  // asks for the compact encoding
  const std::string target;  // the path it upgrades on
  bool failed = false;
  std::string failure;  // where and why: "connect: ...", "handshake: ...", "read: ..."
  void fail(const char* where, const beast::error_code& ec) {
    failed = true;
    failure = std::string(where) + ": " + ec.message();
  }
  // Connect storm, s since t0 (-1: not yet).
  double t_history = -1, t_first_batch = -1, t_full_rate = -1;
  std::uint64_t history_bytes = 0;
  std::deque<double> last_second;  // arrival times of the batches of the last second
  std::atomic<bool> at_full_rate{false};
  // Steady state.
  bool measuring = false, measured = false;  // measured: the steady state has begun
  std::uint64_t batches = 0, bytes = 0, lost = 0, storm_lost = 0;
  std::int64_t last_seq = -1;
  double last_arrival = -1, last_wall = -1;
  std::vector<float> gaps, wall_gaps, latencies;  // ms

  double since_t0() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  void start(int port) {
    auto self = shared_from_this();
    beast::get_lowest_layer(ws).async_connect(
        tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)), [self, port](beast::error_code ec) {
          if (ec) return self->fail("connect", ec);
          self->ws.read_message_max(64 << 20);
          if (self->binary)
            self->ws.set_option(websocket::stream_base::decorator(
                [](websocket::request_type& req) { req.set(beast::http::field::sec_websocket_protocol, "hstsim.binary.v1"); }));
          self->ws.async_handshake("127.0.0.1:" + std::to_string(port), self->target, [self](beast::error_code e) {
            if (e) return self->fail("handshake", e);
            self->read();
          });
        });
  }

  void on_batch(std::string_view head, std::size_t n) {
    const double now = since_t0();
    if (t_first_batch < 0) t_first_batch = now;
    last_second.push_back(now);
    while (!last_second.empty() && last_second.front() < now - 1.0) last_second.pop_front();
    if (t_full_rate < 0 && now - t_first_batch >= 1.0 && static_cast<double>(last_second.size()) >= 0.9 * full_rate) {
      t_full_rate = now;
      at_full_rate = true;
    }
    const auto s = head.find("\"seq\":");
    const std::int64_t seq = s == std::string_view::npos ? -1 : std::atoll(head.data() + s + 6);
    if (!measured && last_seq >= 0 && seq > last_seq + 1) storm_lost += static_cast<std::uint64_t>(seq - last_seq - 1);
    if (measuring) {
      ++batches;
      bytes += n;
      if (last_arrival >= 0) gaps.push_back(static_cast<float>(1e3 * (now - last_arrival)));
      if (last_seq >= 0 && seq > last_seq + 1) lost += static_cast<std::uint64_t>(seq - last_seq - 1);
      const auto w = head.find("\"wall\":");
      if (w != std::string_view::npos) {
        const double wall = std::atof(head.data() + w + 7);
        latencies.push_back(static_cast<float>(unix_ms() - wall));
        if (last_wall >= 0) wall_gaps.push_back(static_cast<float>(wall - last_wall));
        last_wall = wall;
      }
    }
    last_arrival = now;
    last_seq = seq;
  }

  void read() {
    ws.async_read(buf, [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      if (ec) return self->fail(self->t_first_batch < 0 ? "read before the first batch" : "read", ec);
      const auto data = self->buf.cdata();
      // A binary frame's JSON header starts at byte 8 (server/codec/columns_frame.hpp).
      const std::size_t skip = self->ws.got_binary() && data.size() >= 8 ? 8 : 0;
      const std::string_view head(static_cast<const char*>(data.data()) + skip, std::min<std::size_t>(data.size() - skip, 200));
      if (head.starts_with("{\"type\":\"samples\"")) {
        self->on_batch(head, n);
      } else if (head.starts_with("{\"type\":\"history\"") && self->t_history < 0) {
        self->history_bytes += n;
        const auto part = head.find("\"part\":"), parts = head.find("\"parts\":");
        const bool last = part == std::string_view::npos || parts == std::string_view::npos ||
                          std::atoll(head.data() + part + 7) + 1 >= std::atoll(head.data() + parts + 8);
        if (last) self->t_history = self->since_t0();
      }
      self->buf.consume(self->buf.size());
      self->read();
    });
  }
};

/// The client's own lateness: a timer due every 5 ms on the client's io_context, and how late each
/// of its handlers ran (ms). Written on its strand, read by main after the io threads stopped.
struct LagProbe {
  explicit LagProbe(net::io_context& ioc) : timer(net::make_strand(ioc)) {}
  net::steady_timer timer;
  bool measuring = false;
  std::vector<float> lags;
  void arm(Clock::time_point due) {
    timer.expires_at(due);
    timer.async_wait([this, due](beast::error_code ec) {
      if (ec) return;
      const auto now = Clock::now();
      if (measuring) lags.push_back(static_cast<float>(std::chrono::duration<double, std::milli>(now - due).count()));
      arm(std::max(due + std::chrono::milliseconds(5), now));
    });
  }
};

double percentile(std::vector<float> v, double p) {
  if (v.empty()) return 0.0;
  const std::size_t k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// "p50 a p99 b max c" of the values >= 0 (one per client), and how many are missing.
std::string spread(const std::vector<float>& v, const char* unit) {
  std::vector<float> got;
  for (float x : v)
    if (x >= 0) got.push_back(x);
  char line[160];
  std::snprintf(line, sizeof line, "p50 %.2f p99 %.2f max %.2f %s", percentile(got, 0.5), percentile(got, 0.99),
                got.empty() ? 0.0 : *std::max_element(got.begin(), got.end()), unit);
  std::string s = line;
  if (got.size() != v.size()) s += " (" + std::to_string(v.size() - got.size()) + " clients never)";
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string encoding = argc > 6 ? argv[6] : "json";
  if (argc < 4 || argc > 7 || (encoding != "json" && encoding != "binary")) {
    std::fprintf(stderr, "usage: ws_load PORT CLIENTS SECONDS [STORM_LIMIT_S=30] [FULL_RATE=30] [json|binary]\n");
    return 2;
  }
  const int port = std::atoi(argv[1]), n = std::atoi(argv[2]);
  const double seconds = std::atof(argv[3]);
  const double storm_limit = argc > 4 ? std::atof(argv[4]) : 30.0;
  const int full_rate = argc > 5 ? std::atoi(argv[5]) : 30;
  std::vector<std::string> targets;
  if (const char* file = std::getenv("WS_LOAD_TARGETS")) {
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) targets.push_back(line);
    if (targets.empty()) {
      std::fprintf(stderr, "ws_load: WS_LOAD_TARGETS names no path (%s)\n", file);
      return 2;
    }
  } else {
    targets.push_back("/ws");
  }
  net::io_context ioc;
  const Clock::time_point t0 = Clock::now();
  std::vector<std::shared_ptr<Client>> clients;
  for (int i = 0; i < n; ++i) {
    clients.push_back(std::make_shared<Client>(ioc, t0, full_rate, encoding == "binary", targets[static_cast<std::size_t>(i) % targets.size()]));
    clients.back()->start(port);
  }
  LagProbe probe(ioc);
  probe.arm(Clock::now());
  // Two threads: one client thread cannot parse 500 x 30 messages per second and would measure
  // its own queueing instead of the server's latency.
  std::thread io([&] { ioc.run(); });
  std::thread io2([&] { ioc.run(); });

  // The storm: until every client is at full rate, or the limit.
  while (std::chrono::duration<double>(Clock::now() - t0).count() < storm_limit &&
         !std::all_of(clients.begin(), clients.end(), [](const auto& c) { return c->at_full_rate.load(); }))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const double storm = std::chrono::duration<double>(Clock::now() - t0).count();
  std::this_thread::sleep_for(std::chrono::seconds(1));

  std::printf("steady state begins\n");
  std::fflush(stdout);
  for (auto& c : clients) net::post(c->ws.get_executor(), [c] { c->measuring = c->measured = true; });
  net::post(probe.timer.get_executor(), [&probe] { probe.measuring = true; });
  const auto m0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  for (auto& c : clients) net::post(c->ws.get_executor(), [c] { c->measuring = false; });
  net::post(probe.timer.get_executor(), [&probe] { probe.measuring = false; });
  const double wall = std::chrono::duration<double>(Clock::now() - m0).count();
  std::printf("steady state ends\n");
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ioc.stop();
  io.join();
  io2.join();

  std::vector<float> t_history, t_first, t_full, gaps, wall_gaps, latencies;
  std::vector<double> rates;
  std::uint64_t batches = 0, bytes = 0, lost = 0, storm_lost = 0, history_bytes = 0;
  int failed = 0;
  for (auto& c : clients) {
    failed += c->failed;
    t_history.push_back(static_cast<float>(c->t_history));
    t_first.push_back(static_cast<float>(c->t_first_batch));
    t_full.push_back(static_cast<float>(c->t_full_rate));
    history_bytes = std::max(history_bytes, c->history_bytes);
    batches += c->batches;
    bytes += c->bytes;
    lost += c->lost;
    storm_lost += c->storm_lost;
    rates.push_back(static_cast<double>(c->batches) / wall);
    gaps.insert(gaps.end(), c->gaps.begin(), c->gaps.end());
    wall_gaps.insert(wall_gaps.end(), c->wall_gaps.begin(), c->wall_gaps.end());
    latencies.insert(latencies.end(), c->latencies.begin(), c->latencies.end());
  }
  std::sort(rates.begin(), rates.end());
  std::map<std::string, int> failures;
  for (auto& c : clients)
    if (c->failed) ++failures[c->failure];
  for (const auto& [why, count] : failures) std::printf("failed: %d clients, %s\n", count, why.c_str());
  std::printf("connect storm (%s): %d clients at once (failed %d), %s to every client at %d batches/s (limit %.0f s)\n",
              encoding.c_str(), n, failed,
              std::all_of(t_full.begin(), t_full.end(), [](float x) { return x >= 0; }) ? ("took " + std::to_string(storm).substr(0, 5) + " s").c_str() : "not reached",
              full_rate, storm_limit);
  std::printf("  history (%.0f KB) after %s\n", static_cast<double>(history_bytes) / 1e3, spread(t_history, "s").c_str());
  std::printf("  first live batch after %s\n", spread(t_first, "s").c_str());
  std::printf("  full rate after %s\n", spread(t_full, "s").c_str());
  std::printf("  lost before the steady state %llu batches\n", static_cast<unsigned long long>(storm_lost));
  std::printf("steady state over %.1f s: per client min %.1f median %.1f batches/s (%.0f/s, %.1f MB/s in all, %.0f B per batch), gaps p50 %.1f p99 %.1f max %.1f ms, "
              "latency p50 %.1f p99 %.1f ms, lost %llu batches\n",
              wall, rates.front(), rates[rates.size() / 2], static_cast<double>(batches) / wall, static_cast<double>(bytes) / wall / 1e6,
              batches ? static_cast<double>(bytes) / static_cast<double>(batches) : 0.0,
              percentile(gaps, 0.5), percentile(gaps, 0.99), gaps.empty() ? 0.0 : *std::max_element(gaps.begin(), gaps.end()),
              percentile(latencies, 0.5), percentile(latencies, 0.99), static_cast<unsigned long long>(lost));
  std::printf("  which side: gaps between the batches' wall stamps (the server's ticks) p50 %.1f p99 %.1f max %.1f ms; "
              "the client's lateness (a 5 ms timer on its threads, %zu samples) p50 %.2f p99 %.2f max %.2f ms\n",
              percentile(wall_gaps, 0.5), percentile(wall_gaps, 0.99),
              wall_gaps.empty() ? 0.0 : *std::max_element(wall_gaps.begin(), wall_gaps.end()), probe.lags.size(),
              percentile(probe.lags, 0.5), percentile(probe.lags, 0.99),
              probe.lags.empty() ? 0.0 : *std::max_element(probe.lags.begin(), probe.lags.end()));
  return failed ? 1 : 0;
}
