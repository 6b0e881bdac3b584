// GET and POST /api/gains: the flat controller settings; GET /api/gains/schema: what they are.

#include "server/codec/api_codec.hpp"
#include "server/http/api_handlers.hpp"

namespace hstsim::http {

void get_gains(const ApiContext&, const ApiCall& call, const Respond& respond) {
  respond(json_response(200, codec::gains_to_json(call.snap->controller, call.snap->bounds)));
}

void get_gain_schema(const ServerContext& ctx, const ApiCall&, const Respond& respond) {
  respond(json_response(200, codec::gain_schema_json(ctx.controllers)));
}

void post_gains(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  // Checked against the settings as they are now; the simulation checks again when it applies.
  submit_command(ctx, codec::gains_from_body(call.body, call.snap->controller), 200, respond, true);
}

}  // namespace hstsim::http
