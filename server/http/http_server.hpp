#pragma once
// The server as the command line sees it: one port for the dashboard's files, the REST API and
// /ws, for the root session and every session created under /s/{id}/. Beast stays behind this
// header.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/runtime/sim_runner.hpp"
#include "engine/runtime/wall_clock.hpp"
#include "server/codec/plugin_catalog.hpp"

namespace hstsim::http {

class SnapshotService;

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;  // 0: any free port (see HttpServer::port)
  std::string token;
  std::string web_root;  // empty: no static files
  std::string lines_dir;  // the line files clients may name (GET /api/lines); empty: none
  /// The plugin laws clients may name (--controllers; GET /api/controllers); empty: none.
  codec::PluginCatalog controllers;
  std::string base_path;  // a proxy's mount point, e.g. "/hstsim/"; empty: the root
  std::vector<std::string> allow_origins, allow_hosts;
  int threads = 1;       // I/O threads
  std::size_t max_connections = 1024;
  double broadcast_hz = 30.0;
  int ws_write_timeout_s = 10;
  int read_timeout_s = 15;
  std::size_t ws_max_message = 1 << 20;  // bytes; larger WebSocket messages close with 1009
  int shutdown_grace_ms = 300;           // close frames and answers in flight get this long
  // Sessions (POST /api/sessions): each its own run under /s/{id}/.
  std::size_t max_sessions = 64;         // created sessions at once; beyond: 429
  std::chrono::seconds session_idle_timeout{30 * 60};  // no client and no request: ended
  runtime::RunnerOptions session_runner;  // a created session's runner
  /// What a session created without a body loads; unset: what the root session had loaded when
  /// the server started.
  std::optional<runtime::LoadScenario> session_scenario;
  /// This process's name behind a proxy that spreads sessions over several (--instance): the
  /// prefix of every session id it makes. Empty: none.
  std::string instance;
  /// The clock session idle times are measured on; null: the steady clock. Must outlive the server.
  const runtime::WallClock* session_clock = nullptr;
};

class HttpServer {
 public:
  /// Binds at once; throws std::runtime_error with the address when it cannot, and
  /// std::invalid_argument naming the option for a bad allowed host or base path. `root`: the run
  /// served at /api, /ws, /foxglove and / (the root session); null: none (--no-root-session),
  /// and then options.session_scenario must be set.
  HttpServer(runtime::SimRunner* root, SnapshotService* snapshots, ServerOptions options);
  HttpServer(runtime::SimRunner& root, SnapshotService* snapshots, ServerOptions options)
      : HttpServer(&root, snapshots, std::move(options)) {}
  ~HttpServer();

  int port() const;
  /// "/" or the mount point given as base_path, normalised ("/hstsim/").
  const std::string& base_path() const;
  /// Serves on the I/O threads until stop() or SIGINT/SIGTERM (when `handle_signals`).
  void run(bool handle_signals);
  /// Starts the I/O threads and returns (tests).
  void start();
  /// Stops accepting, closes the WebSocket sessions, joins the threads. Idempotent.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hstsim::http
