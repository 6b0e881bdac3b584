#include "server/http/http_server.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "server/codec/api_codec.hpp"
#include "server/http/beast.hpp"
#include "server/http/listener.hpp"
#include "server/http/websocket_session.hpp"

namespace hstsim::http {

/// Everything the server owns. Threads: the I/O threads run ioc; the broadcaster's timer and the
/// signal set live on their own strand of it.
struct HttpServer::Impl {
  Impl(runtime::SimRunner& runner, SnapshotService* snapshots, ServerOptions o)
      : opt(std::move(o)),
        guard(GuardOptions{opt.bind, opt.port, opt.token, opt.allow_hosts, opt.allow_origins}),
        files(opt.web_root.empty() ? nullptr : std::make_unique<StaticFiles>(opt.web_root)),
        api(runner, guard, metrics, files.get(), snapshots),
        strand(net::make_strand(ioc)),
        broadcast_timer(strand),
        signals(strand, SIGINT, SIGTERM),
        stop_timer(ioc) {
    SessionLimits limits;
    limits.max_connections = opt.max_connections;
    limits.ws_write_timeout_s = opt.ws_write_timeout_s;
    limits.read_timeout_s = opt.read_timeout_s;
    limits.max_ws_message = opt.ws_max_message;
    state = std::make_shared<ServerState>(runner, api, guard, metrics, limits);
    beast::error_code ec;
    const auto address = net::ip::make_address(opt.bind, ec);
    if (ec) throw std::runtime_error("--bind: \"" + opt.bind + "\" is not an IP address");
    try {
      listener = std::make_shared<Listener>(ioc, tcp::endpoint{address, static_cast<unsigned short>(opt.port)}, state);
    } catch (const boost::system::system_error& e) {
      throw std::runtime_error("cannot listen on " + opt.bind + ":" + std::to_string(opt.port) + ": " + e.code().message());
    }
    guard.set_port(listener->port());
    last_event = runner.last_event_seq();
  }

  void broadcast() {
    runtime::SimRunner& runner = state->runner;
    runtime::StreamBatch batch = runner.take_stream();
    const auto snap = runner.latest();
    const auto sessions = state->sessions();
    if (!sessions.empty() && (!batch.samples.empty() || snap->version != last_version)) {
      batch.seq = ++sent_batches;  // numbered as sent: a gap at a client is a batch it lost
      // Built once, shared by every session.
      const double wall_ms =
          std::chrono::duration<double, std::milli>(std::chrono::system_clock::now().time_since_epoch()).count();
      auto msg = std::make_shared<const std::string>(codec::batch_to_json(batch, *snap, wall_ms));
      std::size_t n = 0;
      for (const auto& w : sessions)
        if (auto s = w.lock()) {
          s->send_batch(msg);
          ++n;
        }
      metrics.ws_batch_sent(n);
    }
    last_version = snap->version;
    for (const runtime::RunnerEvent& e : runner.events_since(last_event)) {
      last_event = e.seq;
      auto msg = std::make_shared<const std::string>(codec::event_to_json(e).dump());
      for (const auto& w : sessions)
        if (auto s = w.lock()) s->send_control(msg);
    }
  }

  void schedule_broadcast() {
    broadcast_timer.expires_after(std::chrono::microseconds(static_cast<long>(1e6 / opt.broadcast_hz)));
    broadcast_timer.async_wait([this](beast::error_code ec) {
      if (ec || state->stopping) return;
      broadcast();
      schedule_broadcast();
    });
  }

  void begin_stop() {
    if (state->stopping.exchange(true)) return;
    listener->stop();
    net::post(strand, [this] {
      broadcast_timer.cancel();
      beast::error_code ignored;
      signals.cancel(ignored);
    });
    for (const auto& w : state->sessions())
      if (auto s = w.lock()) s->close();
    // Give close frames and in-flight answers a moment, then end the I/O threads.
    stop_timer.expires_after(std::chrono::milliseconds(opt.shutdown_grace_ms));
    stop_timer.async_wait([this](beast::error_code) { ioc.stop(); });
  }

  ServerOptions opt;
  ServerMetrics metrics;
  RequestGuard guard;
  std::unique_ptr<StaticFiles> files;
  Api api;
  net::io_context ioc;
  net::strand<net::io_context::executor_type> strand;
  net::steady_timer broadcast_timer;
  net::signal_set signals;
  net::steady_timer stop_timer;
  std::shared_ptr<ServerState> state;
  std::shared_ptr<Listener> listener;
  std::vector<std::thread> threads;
  std::uint64_t last_version = 0;
  std::uint64_t sent_batches = 0;
  std::uint64_t last_event = 0;
  std::atomic<bool> started{false};
};

HttpServer::HttpServer(runtime::SimRunner& runner, SnapshotService* snapshots, ServerOptions options)
    : impl_(std::make_unique<Impl>(runner, snapshots, std::move(options))) {}

HttpServer::~HttpServer() { stop(); }

int HttpServer::port() const { return impl_->listener->port(); }

void HttpServer::start() {
  if (impl_->started.exchange(true)) return;
  impl_->listener->run();
  impl_->schedule_broadcast();
  const int n = std::max(1, impl_->opt.threads);
  for (int i = 0; i < n; ++i) impl_->threads.emplace_back([this] { impl_->ioc.run(); });
}

void HttpServer::run(bool handle_signals) {
  if (handle_signals) {
    impl_->signals.async_wait([this](beast::error_code ec, int sig) {
      if (ec) return;
      std::fprintf(stderr, "hstsim serve: %s, shutting down\n", sig == SIGINT ? "SIGINT" : "SIGTERM");
      impl_->begin_stop();
    });
  }
  start();
  for (std::thread& t : impl_->threads) t.join();
  impl_->threads.clear();
}

void HttpServer::stop() {
  if (!impl_ || !impl_->started) return;
  // The I/O threads may also be in run(); begin_stop is idempotent.
  impl_->begin_stop();
  for (std::thread& t : impl_->threads)
    if (t.joinable()) t.join();
  impl_->threads.clear();
}

}  // namespace hstsim::http
