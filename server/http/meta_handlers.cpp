// GET /api/meta (the enumerations and ranges), GET /api/controllers (the plugin laws), GET /api/openapi.json and GET /metrics (Prometheus
// text).

#include <optional>

#include "server/codec/api_codec.hpp"
#include "server/http/api.hpp"
#include "server/http/api_handlers.hpp"
#include "server/http/live_session.hpp"
#include "server/http/session_registry.hpp"
#include "server/http/server_metrics.hpp"

namespace hstsim::http {

void get_meta(const ServerContext& ctx, const ApiCall&, const Respond& respond) {
  respond(json_response(200, codec::meta_json(!ctx.controllers.empty())));
}

void get_controllers(const ServerContext& ctx, const ApiCall&, const Respond& respond) {
  respond(json_response(200, codec::controllers_json(ctx.controllers)));
}

void get_openapi(const ServerContext& ctx, const ApiCall&, const Respond& respond) {
  respond({200, "application/json", ctx.openapi, {}});
}

void get_metrics(const ServerContext& ctx, const ApiCall&, const Respond& respond) {
  // The runner's series are the session's the path is under (the root's at /metrics); a server
  // without a root session has none there, and its sessions' figures still.
  const std::optional<runtime::RunnerStats> runner =
      ctx.session ? std::optional<runtime::RunnerStats>(ctx.session->runner().stats()) : std::nullopt;
  respond({200, "text/plain; version=0.0.4; charset=utf-8", ctx.metrics.scrape(runner ? &*runner : nullptr, ctx.sessions.counts()), {}});
}

}  // namespace hstsim::http
