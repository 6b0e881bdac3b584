#pragma once
// The ranges of the controller settings, in one table shared by scenario validation and live
// gain updates, so that a value a file may not hold cannot be set over REST either.

#include <optional>
#include <vector>

#include "engine/core/command.hpp"

namespace hstsim {

struct ControllerSpec;

/// Range errors of a controller spec; fields are relative to "controller" ("gains.rho").
std::vector<Error> check_controller(const ControllerSpec& c, int motors);

/// Applies a partial update atomically: on error (kind invalid, path = the update's name,
/// "gamma_rho"),
/// `c` is left unchanged.
std::optional<Error> apply_gains(ControllerSpec& c, const GainUpdate& update);

/// The flat gain names of GET/POST /api/gains, in display order.
const std::vector<const char*>& gain_names();

/// Reads a gain by its flat name (switching excluded); nullopt for an unknown name or a setting
/// left unset (read an effective_controller() for the values a run uses).
std::optional<double> gain_value(const ControllerSpec& c, const char* name);

}  // namespace hstsim
