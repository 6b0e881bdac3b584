// GET /api/snapshot.png: the live run's track plot, rendered by the render thread.

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "server/codec/json_reader.hpp"
#include "server/http/api.hpp"
#include "server/http/api_handlers.hpp"
#include "server/http/live_session.hpp"
#include "server/http/server_metrics.hpp"
#include "server/render/snapshot_look.hpp"

namespace hstsim::http {

namespace {

using Clock = std::chrono::steady_clock;

/// The render request from the query; throws Refusal naming a wrong parameter.
SnapshotService::Request read_request(const HttpRequest& req) {
  SnapshotService::Request sr;
  const auto given = [&](const char* name) -> std::optional<std::string> {
    const auto it = req.query.find(name);
    return it == req.query.end() ? std::nullopt : std::optional<std::string>(it->second);
  };
  std::vector<Error> refused;
  sr.look = render::read_snapshot_look({given("width"), given("height"), given("theme"), given("panels")}, refused);
  if (!refused.empty()) throw Refusal(std::move(refused));
  sr.from = query_number(req, "from").value_or(0.0);
  sr.to = query_number(req, "to").value_or(0.0);
  if (req.query.count("to") && sr.to <= sr.from) throw Refusal("to", "must be after from");
  return sr;
}

}  // namespace

void get_snapshot(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  SnapshotService::Request sr = read_request(call.req);
  sr.runner = std::shared_ptr<const runtime::SimRunner>(ctx.session, &ctx.session->runner());  // held while it draws
  if (!ctx.snapshots) return respond(error_response(503, "", "no renderer is available in this server"));
  ServerMetrics* metrics = &ctx.metrics;
  const auto t0 = Clock::now();
  const bool queued = ctx.snapshots->render(sr, [respond, metrics, t0](std::vector<std::uint8_t> png, std::string err) {
    metrics->render(err.empty(), std::chrono::duration<double>(Clock::now() - t0).count());
    if (!err.empty()) return respond(error_response(500, "", "render failed: " + err));
    HttpResponse r{200, "image/png", std::string(png.begin(), png.end()), {}};
    r.headers.emplace_back("Cache-Control", "no-store");
    respond(r);
  });
  if (!queued) respond(error_response(503, "", "the renderer is busy; retry shortly"));
}

}  // namespace hstsim::http
