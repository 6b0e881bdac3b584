#include "server/codec/run_overrides.hpp"

#include "server/codec/controller_choice.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::codec {

void apply_run_overrides(Scenario& sc, const RunOverrides& o) {
  if (o.dt) sc.dt = *o.dt;
  if (o.duration) sc.duration = *o.duration;
  if (o.output_every) sc.output_every = *o.output_every;
  if (o.controller) apply_controller_choice(parse_controller_choice(*o.controller, "--controller"), sc.controller);
  std::vector<Error> errors = validate(sc);
  if (errors.empty()) return;
  for (Error& e : errors) {
    if (e.path == "dt" && o.dt) e.path = "--dt";
    if (e.path == "duration" && o.duration) e.path = "--duration";
    if (e.path == "output_every" && o.output_every) e.path = "--output-every";
  }
  throw Refusal(std::move(errors));
}

}  // namespace hstsim::codec
