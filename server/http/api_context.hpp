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
#include "server/http/http_types.hpp"

namespace hstsim::http {

class RequestGuard;
class ServerMetrics;
class StaticFiles;
class SnapshotService;
class StateCache;
class ExportPool;

struct ApiContext {
  runtime::SimRunner& runner;
  const RequestGuard& guard;
  ServerMetrics& metrics;
  const StaticFiles* files;     // null: no dashboard files
  SnapshotService* snapshots;   // null: no renderer
  ExportPool& exports;          // the replays of exact trace exports
  const std::string& openapi;   // the OpenAPI document as this server serves it (its mount point)
  const StateCache& state;      // GET /api/state's body per published snapshot
  const std::string& lines_dir; // where `"line": "name"` of a posted scenario is read; "" : none
  const codec::LineResolver& lines;  // that directory's lines by file name; empty without one
};

/// One routed request.
struct ApiCall {
  const HttpRequest& req;
  const nlohmann::json& body;                       // parsed for routes with a JSON body, else null
  const std::string& param;                         // the route pattern's "{name}" part
  std::shared_ptr<const runtime::Snapshot> snap;    // the run as of this request
};

using ApiHandler = void (*)(const ApiContext& ctx, const ApiCall& call, const Respond& respond);

HttpResponse json_response(int status, const nlohmann::json& body);
/// The HTTP status of a refusal of this kind: invalid 400, not_found 404, conflict 409.
int http_status(ErrorKind kind);
/// A refusal of the request's content or of the run's state: the status from the first error's
/// kind, the body codec::error_json(errors).
HttpResponse error_response(const std::vector<Error>& errors);
/// A refusal of the protocol (codec::error_json(field, message): no kind).
HttpResponse error_response(int status, const std::string& field, const std::string& message);

/// A query parameter as a finite number; nullopt when absent or empty; throws CodecError naming
/// the parameter otherwise.
std::optional<double> query_number(const HttpRequest& req, const char* name);

/// Queues a command; answers `ok_status` {"ok", "t", "seq", "id"?, "state", "gains"?} once the
/// simulation applied it, an error once it refused it, 429 when the queue is full.
void submit_command(const ApiContext& ctx, runtime::RunnerCommand cmd, int ok_status, const Respond& respond,
                    bool with_gains);

}  // namespace hstsim::http
