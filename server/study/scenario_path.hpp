#pragma once
// A field of a scenario named by its path in the scenario's complete JSON form, as the codec's
// error messages name fields: `faults[0].from`, `faults[0].force[0].const`,
// `disturbance[1].signal[0].exp_rise.amp`, `controller.switching.kind`.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace hstsim::study {

struct PathStep {
  std::string key;       // an object member, or empty for an array index
  std::size_t index = 0;
};

/// `key(.key | [index])*`, keys of letters, digits and underscores. Throws Refusal at
/// `where` for anything else.
std::vector<PathStep> parse_scenario_path(const std::string& path, const std::string& where);

/// The value at `steps` in `doc`, or throws Refusal at `where` naming the first step
/// that does not exist and what is there instead ("faults[3]: the scenario has 3 faults (0..2)",
/// "controller.gain: no such field; controller has kind, r1, r2, ...").
nlohmann::json& field_at(nlohmann::json& doc, const std::vector<PathStep>& steps, const std::string& path,
                         const std::string& where);

}  // namespace hstsim::study
