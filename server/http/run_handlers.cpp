// GET /api/health, GET /api/state, POST /api/control, POST /api/speed.

#include "hstsim_version.hpp"
#include "server/codec/api_codec.hpp"
#include "server/http/api.hpp"
#include "server/http/api_handlers.hpp"
#include "server/http/state_cache.hpp"

namespace hstsim::http {

void get_health(const ServerContext& ctx, const ApiCall&, const Respond& respond) {
  respond(json_response(200, {{"status", "ok"},
                              {"version", kVersion},
                              {"renderer", ctx.snapshots ? ctx.snapshots->backend() : "none"}}));
}

void get_state(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  respond(ctx.state.answer(call.snap));
}

void post_control(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  submit_command(ctx, codec::control_from_json(call.body), 200, respond, false);
}

void post_speed(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  submit_command(ctx, codec::speed_from_json(call.body), 200, respond, false);
}

}  // namespace hstsim::http
