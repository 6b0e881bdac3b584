#pragma once
// The command-line overrides of a scenario that `hstsim run` and `hstsim batch` take (--dt,
// --duration, --output-every, --controller), applied in one place so that both refuse the same
// values with the same words.

#include <optional>
#include <string>

#include "engine/core/scenario.hpp"

namespace hstsim::codec {

struct RunOverrides {
  std::optional<double> dt;            // s
  std::optional<double> duration;      // s
  std::optional<double> output_every;  // s
  std::optional<std::string> controller;  // adaptive | fixed_gain | pid | plugin:FILE (controller_choice.hpp)
};

/// Applies the overrides to `scenario` and validates the result; an error caused by an override
/// names its flag ("--dt: must be > 0") rather than the field. Throws Refusal with every error.
void apply_run_overrides(Scenario& scenario, const RunOverrides& overrides);

}  // namespace hstsim::codec
