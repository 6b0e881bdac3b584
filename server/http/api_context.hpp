#pragma once
// What every REST handler gets: the server's parts (ApiContext), the request as routed (ApiCall)
// and the answer's sink; and the few helpers they share (JSON answers, error answers, query
// numbers, queuing a command whose answer comes once the simulation applied it).

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>

#include "engine/runtime/sim_runner.hpp"
#include "server/codec/line_codec.hpp"
#include "server/codec/plugin_catalog.hpp"
#include "server/http/http_types.hpp"

namespace hstsim::http {

class RequestGuard;
class ServerMetrics;
class StaticFiles;
class SnapshotService;
class StateCache;
class ExportPool;
class LiveSession;
class SessionRegistry;

/// A request's context: the session it is for (its runner and state cache) and the server's parts.
struct ApiContext {
  runtime::SimRunner& runner;   // session's
  const std::shared_ptr<LiveSession>& session;  // the session the request is for
  const RequestGuard& guard;
  ServerMetrics& metrics;
  const StaticFiles* files;     // null: no dashboard files
  SnapshotService* snapshots;   // null: no renderer
  ExportPool& exports;          // the replays of exact trace exports
  const StateCache& state;      // GET /api/state's body per published snapshot, the session's
  const std::string& lines_dir; // where `"line": "name"` of a posted scenario is read; "" : none
  const codec::LineResolver& lines;  // that directory's lines by file name; empty without one
  SessionRegistry* sessions;    // the server's sessions (POST /api/sessions ...); null: none
  const codec::PluginCatalog& controllers;  // the plugin laws a scenario may name (--controllers)
  const codec::PluginLoader& plugins;       // of controllers; empty without any
};

/// One routed request.
struct ApiCall {
  const HttpRequest& req;
  const nlohmann::json& body;                       // parsed for routes with a JSON body, else null
  const std::string& param;                         // the route pattern's "{name}" part
  std::shared_ptr<const runtime::Snapshot> snap;    // the run as of this request
};

using ApiHandler = void (*)(const ApiContext& ctx, const ApiCall& call, const Respond& respond);

/// What the server's own endpoints get (health, the documents, the sessions): no session.
struct ServerContext {
  SessionRegistry& sessions;
  const LiveSession* session;   // the session the path is under (the root's elsewhere); null: none
  const RequestGuard& guard;
  ServerMetrics& metrics;
  SnapshotService* snapshots;   // null: no renderer
  const std::string& openapi;
  const std::string& lines_dir; // where `"line": "name"` is read; "": none
  const codec::LineResolver& lines;
  const std::string& mount;  // "/" or the --base-path prefix: where the sessions' links start
  const codec::PluginCatalog& controllers;  // the plugin laws a scenario may name (--controllers)
  const codec::PluginLoader& plugins;       // of controllers; empty without any
};
using SessionsHandler = void (*)(const ServerContext& ctx, const ApiCall& call, const Respond& respond);

HttpResponse json_response(int status, const nlohmann::json& body);
/// The HTTP status of a refusal of this kind: invalid 400, not_found 404, conflict 409.
int http_status(ErrorKind kind);
/// A refusal of the request's content or of the run's state: the status from the first error's
/// kind, the body codec::error_json(errors).
HttpResponse error_response(const std::vector<Error>& errors);
/// A refusal of the protocol (codec::error_json(field, message): no kind).
HttpResponse error_response(int status, const std::string& field, const std::string& message);

/// What a request may do with a session: the one rule for REST, the dashboard's WebSocket and
/// Foxglove. The root session: anyone, or with the operator's --token set, whoever offers it
/// (nobody else, not even to watch). A created one: its token or the operator's steers, none
/// watches (the id is the right to watch), another token is refused.
struct SessionAccess {
  enum class Right { steer, watch, refused };
  Right right = Right::refused;
  int status = 0;       // refused, or a watcher that would steer: 401 (no token) or 403
  std::string message;  // why not, when not steer
};
/// `allow_query`: a ?token= counts as well (WebSocket upgrades, whose browsers cannot set headers).
SessionAccess session_access(const RequestGuard& guard, const HttpRequest& req, const LiveSession& session, bool allow_query);

/// The refusal of a request that must steer `session` and may not (401 with WWW-Authenticate, or
/// 403), or nullopt when it may.
std::optional<HttpResponse> steering_refusal(const RequestGuard& guard, const HttpRequest& req, const LiveSession& session);

/// A query parameter as a finite number; nullopt when absent or empty; throws Refusal naming
/// the parameter otherwise.
std::optional<double> query_number(const HttpRequest& req, const char* name);

/// Queues a command; answers `ok_status` {"ok", "t", "seq", "id"?, "state", "gains"?} once the
/// simulation applied it, an error once it refused it, 429 when the queue is full.
void submit_command(const ApiContext& ctx, runtime::RunnerCommand cmd, int ok_status, const Respond& respond,
                    bool with_gains);

}  // namespace hstsim::http
