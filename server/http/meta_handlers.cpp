// GET /api/openapi.json and GET /metrics (Prometheus text).

#include "server/http/api.hpp"
#include "server/http/api_handlers.hpp"
#include "server/http/session_registry.hpp"
#include "server/http/server_metrics.hpp"

namespace hstsim::http {

void get_openapi(const ServerContext& ctx, const ApiCall&, const Respond& respond) {
  respond({200, "application/json", ctx.openapi, {}});
}

void get_metrics(const ApiContext& ctx, const ApiCall&, const Respond& respond) {
  respond({200, "text/plain; version=0.0.4; charset=utf-8", ctx.metrics.scrape(ctx.runner.stats(), ctx.sessions ? ctx.sessions->counts() : SessionCounts{}), {}});
}

}  // namespace hstsim::http
