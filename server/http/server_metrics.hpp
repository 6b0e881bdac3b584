#pragma once
// The server's Prometheus metrics (prometheus-cpp's registry and text format): requests and
// latencies per route, WebSocket clients and batches, and the runner's figures read at scrape.
// Names follow Prometheus' conventions (promtool check metrics): a `_total` series is a counter,
// durations are in seconds; the names are part of the interface (server/INTERFACES.md).

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

namespace prometheus {
class Registry;
class Counter;
class Gauge;
template <typename T>
class Family;
class Histogram;
}  // namespace prometheus

namespace hstsim::runtime {
struct RunnerStats;
}

namespace hstsim::http {

struct SessionCounts;

class ServerMetrics {
 public:
  ServerMetrics();
  ~ServerMetrics();

  /// The series a request on `route` answered with `status` counts in. Its handles stay valid for
  /// the life of the metrics, so that a caller answering the same route again (a keep-alive
  /// connection polling) keeps them instead of looking them up under the lock.
  struct RouteSeries {
    prometheus::Counter* requests = nullptr;
    prometheus::Histogram* latency = nullptr;
  };
  RouteSeries series(std::string_view route, int status);
  /// One request on `route` (a route pattern, never a raw path) answered with `status`.
  void request(std::string_view route, int status, double seconds) { request(series(route, status), seconds); }
  /// The same on series already looked up. Any thread (counters and histograms are thread-safe).
  static void request(const RouteSeries& s, double seconds);
  void ws_opened();
  void ws_closed();
  void ws_batch_sent(std::size_t clients);
  void ws_batch_dropped();
  /// The time between two broadcast ticks, and from a tick's batch to its last client's write
  /// (tick_delivery.hpp); once per tick each, so a histogram's lock costs nothing per write.
  void ws_tick_interval(double seconds);
  void ws_tick_delivered(double seconds);
  void render(bool ok, double seconds);

  /// The text exposition, with the runner's (null: none) and the sessions' figures sampled now.
  std::string scrape(const runtime::RunnerStats* runner, const SessionCounts& sessions);

  std::int64_t ws_clients() const { return clients_.load(); }
  std::uint64_t dropped_batches() const { return dropped_.load(); }

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* latency_;
  prometheus::Gauge* clients_gauge_;
  prometheus::Counter* batches_sent_;
  prometheus::Counter* batches_dropped_;
  prometheus::Histogram* tick_interval_;
  prometheus::Histogram* tick_delivery_;
  prometheus::Counter* renders_ok_;
  prometheus::Counter* renders_failed_;
  prometheus::Histogram* render_seconds_;
  // The request series already made, by (route, status): prometheus-cpp's Family::Add builds a
  // label map, hashes it and constructs a histogram on every call, a cost per request.
  std::mutex series_mu_;
  std::map<std::string, std::map<int, RouteSeries>, std::less<>> series_;  // guarded by series_mu_
  std::atomic<std::int64_t> clients_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace hstsim::http
