#pragma once
// The REST API of server/INTERFACES.md over the runner, without Beast: static files, the guards of
// state-changing calls, then the route table (route_table.cpp) and its handlers (*_handlers.cpp).
// Handlers never wait on the simulation thread: a command is queued with a completion that sends
// the answer once the simulation applied it (or refused it, and then nothing changed).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/runtime/sim_runner.hpp"
#include "server/http/api_context.hpp"
#include "server/http/base_path.hpp"
#include "server/http/export_pool.hpp"
#include "server/http/http_types.hpp"
#include "server/http/live_session.hpp"
#include "server/http/request_guard.hpp"
#include "server/http/route_table.hpp"
#include "server/http/server_metrics.hpp"
#include "server/http/session_registry.hpp"
#include "server/http/static_files.hpp"
#include "server/render/snapshot_look.hpp"

namespace hstsim::http {

/// Renders the live run's track plot (implemented over the render thread).
class SnapshotService {
 public:
  struct Request {
    render::SnapshotLook look;    // size, theme, panels
    double from = 0.0, to = 0.0;  // s; to <= from means the whole history
    /// The session's runner, held for as long as the render needs it; null: the service's own.
    std::shared_ptr<const runtime::SimRunner> runner;
  };
  using Done = std::function<void(std::vector<std::uint8_t> png, std::string error)>;
  virtual ~SnapshotService() = default;
  /// Queues a render; false when busy. `done` is called from the render thread.
  virtual bool render(const Request& request, Done done) = 0;
  virtual std::string backend() const = 0;
};

class Api {
 public:
  static constexpr std::size_t kMaxBody = 1 << 20;  // bytes; the session enforces it too

  /// `mount`: where a reverse proxy mounts the server (--base-path); the OpenAPI document then
  /// names it as its server. Requests reach handle() with the prefix already taken off.
  /// `sessions`: the server's sessions, the root one included; must outlive the Api.
  Api(SessionRegistry& sessions, const RequestGuard& guard, ServerMetrics& metrics, const StaticFiles* files,
      SnapshotService* snapshots, const BasePath& mount = BasePath(), std::string lines_dir = "",
      codec::PluginCatalog controllers = codec::PluginCatalog());

  /// Where a request goes, worked out once: its route in the table (for API paths) and the label
  /// metrics count it under ("GET /api/faults", "OTHER /api/state", "unknown", "static"), a view
  /// of storage that lives as long as the program.
  /// What a request is, decided once from its method and path.
  enum class RouteKind {
    static_file,     // outside /api/ and /metrics: a file of the dashboard
    no_endpoint,     // under /api/, no such path (404)
    wrong_method,    // a path the table has, not with this method (405 with Allow)
    session,         // a session's endpoint: needs a session, steering needs its right
    server,          // the server's own, answered with or without a session
    server_only,     // the server's own and not under /s/{id}/ (the sessions themselves)
  };
  struct Routed {
    RouteKind kind = RouteKind::static_file;
    RouteMatch match;
    std::string_view label;
  };
  /// The label of a request for a static file (any path outside /api/ and /metrics).
  static constexpr std::string_view kStaticLabel = "static";
  static Routed route(const HttpRequest& req);

  /// The session a request is for: under /s/{id}/ that session (the prefix taken off req.path),
  /// elsewhere the root session (null when the server has none). A path under /s/ naming no
  /// session gets `refusal` (404; "/s/{id}" without its slash: a redirect to it).
  struct Entered {
    std::shared_ptr<LiveSession> session;
    std::optional<HttpResponse> refusal;
  };
  Entered enter_session(HttpRequest& req) const;

  /// Answers one request for `session` (enter_session's) whose Host header was already checked;
  /// `routed` is route(req), whose decision (static file or API) is not made again. `respond` is
  /// called exactly once, possibly later and from another thread.
  void handle(const HttpRequest& req, const Routed& routed, const std::shared_ptr<LiveSession>& session, Respond respond);
  /// The same from the raw path: enter_session, route, handle.
  void handle(HttpRequest req, Respond respond);

  /// The lines a scenario may name (`"line": "x.json"`): the files of --lines-dir, for the
  /// WebSocket's `scenario` op as for POST /api/scenario. Empty without a lines directory. Set
  /// once, here; the /ws sessions refer to it, and any thread may call it.
  const codec::LineResolver& lines() const { return lines_; }
  /// The plugin laws a scenario may name (controller.plugin.name), as lines() is.
  const codec::PluginLoader& plugins() const { return plugins_; }

 private:
  std::string openapi_;
  std::string mount_;  // "/" or the --base-path prefix
  std::string lines_dir_;
  codec::LineResolver lines_;  // of lines_dir_
  codec::PluginCatalog controllers_;
  codec::PluginLoader plugins_;  // of controllers_
  SessionRegistry& sessions_;
  /// Two replays at a time (the machine's other cores belong to the run and the I/O), two more
  /// waiting. A job holds what it answers with (its scenario, its respond), nothing of a context.
  ExportPool exports_{2, 2};
  const RequestGuard& guard_;
  ServerMetrics& metrics_;
  const StaticFiles* files_;
  SnapshotService* snapshots_;
};

/// The OpenAPI document served at /api/openapi.json.
const std::string& openapi_document();
/// The same document for a server mounted at `mount`: "servers": [{"url": "/hstsim"}] when it is
/// not the root (paths then resolve under the mount), unchanged otherwise. `plugins_loaded`: the
/// server offers plugin laws (--controllers), so that its sessions take the kind plugin.
std::string openapi_document(const BasePath& mount, bool plugins_loaded = false);

}  // namespace hstsim::http
