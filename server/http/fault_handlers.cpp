// GET and POST /api/faults, DELETE /api/faults/{id}.

#include <charconv>

#include "server/codec/api_codec.hpp"
#include "server/http/api_handlers.hpp"

namespace hstsim::http {

void get_faults(const ApiContext&, const ApiCall& call, const Respond& respond) {
  respond(json_response(200, codec::faults_to_json(call.snap->faults)));
}

void post_fault(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  submit_command(ctx, codec::fault_from_body(call.body), 201, respond, false);
}

void delete_fault(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  const std::string& text = call.param;
  int id = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), id);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || id < 1)
    throw Refusal("id", "the fault id must be a positive integer");
  submit_command(ctx, Command{RepairFault{id}}, 200, respond, false);
}

}  // namespace hstsim::http
