#include "server/http/http_server.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "server/http/beast.hpp"
#include "engine/runtime/thread_name.hpp"
#include "server/http/listener.hpp"
#include "server/http/session_registry.hpp"
#include "server/http/stream_broadcaster.hpp"
#include "server/http/tick_schedule.hpp"
#include "server/http/websocket_session.hpp"

namespace hstsim::http {

/// Everything the server owns. Threads: the I/O threads run ioc; the broadcaster's timer and the
/// signal set live on their own strand of it.
///
/// Shutdown has one owner: begin_stop() only signals (any thread, also the I/O threads, where the
/// signal handler runs), and the I/O threads are joined exactly once, by the first thread that
/// waits for them (run(), or stop() from outside the I/O threads); any other waiter blocks until
/// that join is done. So run() and stop() on two threads never join the same thread twice.
namespace {

SessionOptions session_options(const ServerOptions& o, runtime::SimRunner* root) {
  SessionOptions s;
  s.max_sessions = o.max_sessions;
  s.idle_timeout = o.session_idle_timeout;
  s.runner = o.session_runner;
  s.instance = o.instance;
  if (o.session_scenario) {
    s.initial = *o.session_scenario;
  } else {
    if (!root) throw std::invalid_argument("a server without a root session needs the scenario its sessions load");
    runtime::RecordedSession loaded = root->loaded_session();
    s.initial = {std::move(loaded.scenario), std::move(loaded.compare)};
  }
  return s;
}

/// This process, Unix ms at start: the root session's Foxglove serverInfo.sessionId.
std::string process_session_id() {
  return std::to_string(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

}  // namespace

struct HttpServer::Impl {
  Impl(runtime::SimRunner* root, SnapshotService* snapshots, ServerOptions o)
      : opt(std::move(o)),
        mount(opt.base_path),
        guard(GuardOptions{opt.bind, opt.token, opt.allow_hosts, opt.allow_origins}),
        files(opt.web_root.empty() ? nullptr : std::make_unique<StaticFiles>(opt.web_root)),
        sessions(session_options(opt, root), opt.session_clock ? *opt.session_clock : runtime::WallClock::steady()),
        api(sessions, guard, metrics, files.get(), snapshots, mount, opt.lines_dir, opt.controllers),
        ticks(clock, opt.broadcast_hz),
        strand(net::make_strand(ioc)),
        broadcast_timer(strand),
        signals(strand, SIGINT, SIGTERM),
        stop_timer(ioc) {
    SessionLimits limits;
    limits.max_connections = opt.max_connections;
    limits.ws_write_timeout_s = opt.ws_write_timeout_s;
    limits.read_timeout_s = opt.read_timeout_s;
    limits.max_ws_message = opt.ws_max_message;
    if (root) sessions.set_root(std::make_shared<LiveSession>(*root, process_session_id(), sessions.clock()));
    state = std::make_shared<ServerState>(sessions, api, guard, metrics, limits, mount);
    beast::error_code ec;
    const auto address = net::ip::make_address(opt.bind, ec);
    if (ec) throw std::runtime_error("--bind: \"" + opt.bind + "\" is not an IP address");
    try {
      listener = std::make_shared<Listener>(ioc, tcp::endpoint{address, static_cast<unsigned short>(opt.port)}, state, opt.threads > 1);
    } catch (const boost::system::system_error& e) {
      throw std::runtime_error("cannot listen on " + opt.bind + ":" + std::to_string(opt.port) + ": " + e.code().message());
    }
  }

  /// One tick of every session's stream (stream_broadcaster.hpp), each fanned out to its clients;
  /// about once a second, the idle sessions end.
  void broadcast() {
    const auto now = clock.now();
    if (last_tick) metrics.ws_tick_interval(std::chrono::duration<double>(now - *last_tick).count());
    last_tick = now;
    const double wall_ms =
        std::chrono::duration<double, std::milli>(std::chrono::system_clock::now().time_since_epoch()).count();
    for (const std::shared_ptr<LiveSession>& s : sessions.all()) broadcast(*s, wall_ms);
    if (++ticks_since_expiry >= static_cast<int>(opt.broadcast_hz)) {
      ticks_since_expiry = 0;
      sessions.expire();
    }
  }

  void broadcast(LiveSession& session, double wall_ms) {
    Broadcast tick = session.broadcaster().tick(session.client_count(), wall_ms);
    if (!tick.batch && tick.events.empty() && !tick.gains_changed) return;
    if (tick.batch)
      tick.delivery = std::make_shared<const TickDelivery>(
          clock, [m = &metrics](runtime::WallClock::duration d) { m->ws_tick_delivered(std::chrono::duration<double>(d).count()); });
    auto b = std::make_shared<const Broadcast>(std::move(tick));
    // The clients as they are once the tick has taken its events, not before: with several I/O
    // threads, a client that registers (then reads its hello's last_event) while the tick is
    // being made still gets the tick's events its hello did not count. One that registers later
    // counted them all; DashboardProtocol leaves out what a hello counted. So the list is copied
    // here, once per tick, and the listeners the tick is made for are only counted before.
    std::size_t n = 0;
    for (const auto& w : session.clients())
      if (auto c = w.lock()) {
        c->deliver(b);  // each client takes what its protocol sends
        ++n;
      }
    if (b->batch) metrics.ws_batch_sent(n);
  }

  void schedule_broadcast() {
    broadcast_timer.expires_at(ticks.next());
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
    for (const std::shared_ptr<LiveSession>& session : sessions.all())
      for (const auto& w : session->clients())
        if (auto c = w.lock()) c->close();
    // Give close frames and in-flight answers a moment, then end the I/O threads.
    stop_timer.expires_after(std::chrono::milliseconds(opt.shutdown_grace_ms));
    stop_timer.async_wait([this](beast::error_code) { ioc.stop(); });
  }

  ServerOptions opt;
  BasePath mount;  // where a reverse proxy mounts the server
  ServerMetrics metrics;
  RequestGuard guard;
  std::unique_ptr<StaticFiles> files;
  // Before ioc, so destroyed after it: the connections, owned by ioc's handlers and gone with
  // them, refer to the sessions and the Api (ServerState::api, each /ws protocol's lines).
  SessionRegistry sessions;
  Api api;
  const runtime::WallClock& clock = runtime::WallClock::steady();
  TickSchedule ticks;
  int ticks_since_expiry = 0;  // the broadcast strand, as last_tick
  std::optional<runtime::WallClock::time_point> last_tick;
  // Told how many threads run it, as the minimal Beast server is: with one, Asio queues the
  // completions an I/O thread makes for itself without taking the scheduler's lock.
  net::io_context ioc{std::max(1, opt.threads)};
  net::strand<net::io_context::executor_type> strand;
  net::steady_timer broadcast_timer;
  net::signal_set signals;
  net::steady_timer stop_timer;
  std::shared_ptr<ServerState> state;
  std::shared_ptr<Listener> listener;

  /// Starts the I/O threads once; false if they were started before.
  bool start_threads() {
    std::lock_guard lk(threads_mu);
    if (started) return false;
    started = true;
    listener->run();
    schedule_broadcast();
    const int n = std::max(1, opt.threads);
    for (int i = 0; i < n; ++i) threads.emplace_back([this] {
      runtime::name_this_thread("hstsim-io");
      ioc.run();
    });
    return true;
  }

  /// Blocks until the I/O threads have ended: joins them if no other thread does, else waits
  /// for the one that does. Never called on an I/O thread (it would wait for itself).
  void join_threads() {
    std::unique_lock lk(threads_mu);
    if (joining) {
      joined_cv.wait(lk, [this] { return joined; });
      return;
    }
    joining = true;
    std::vector<std::thread> mine = std::move(threads);
    lk.unlock();
    for (std::thread& t : mine) t.join();
    // The created sessions' runners stop while the io_context still stands: a command they have
    // not answered holds a connection of it.
    sessions.end_all();
    lk.lock();
    joined = true;
    joined_cv.notify_all();
  }

  bool on_io_thread() { return ioc.get_executor().running_in_this_thread(); }

  // Guarded by threads_mu.
  std::mutex threads_mu;
  std::condition_variable joined_cv;
  std::vector<std::thread> threads;
  bool started = false;
  bool joining = false;  // a thread owns the join
  bool joined = false;   // and has finished it
};

HttpServer::HttpServer(runtime::SimRunner* root, SnapshotService* snapshots, ServerOptions options)
    : impl_(std::make_unique<Impl>(root, snapshots, std::move(options))) {}

HttpServer::~HttpServer() { stop(); }

int HttpServer::port() const { return impl_->listener->port(); }

const std::string& HttpServer::base_path() const { return impl_->mount.prefix(); }

void HttpServer::start() { impl_->start_threads(); }

void HttpServer::run(bool handle_signals) {
  if (handle_signals) {
    // On the strand, as begin_stop's cancel of the signal set is.
    net::post(impl_->strand, [impl = impl_.get()] {
      impl->signals.async_wait([impl](beast::error_code ec, int sig) {
        if (ec) return;
        std::fprintf(stderr, "hstsim serve: %s, shutting down\n", sig == SIGINT ? "SIGINT" : "SIGTERM");
        impl->begin_stop();
      });
    });
  }
  impl_->start_threads();
  impl_->join_threads();
}

void HttpServer::stop() {
  if (!impl_) return;
  {
    std::lock_guard lk(impl_->threads_mu);
    if (!impl_->started) return;
  }
  impl_->begin_stop();  // idempotent
  // On an I/O thread (a handler, the signal handler) stopping only signals: run()'s caller or a
  // later stop() from outside joins.
  if (!impl_->on_io_thread()) impl_->join_threads();
}

}  // namespace hstsim::http
