#pragma once
// The short name of a scenario's mode: one rule for every output that names modes (the
// snapshot's mode strip, the dashboard's shading and status line through GET /api/state, the
// "mode" events). "M1" for the first; the others add what sets them apart from it:
// "M2: tunnel" (more quadratic drag), "M3: slope+curve", "load" for another mass.

#include <cstddef>
#include <string>

#include "engine/core/scenario.hpp"

namespace hstsim {

/// The label of scenario.modes[i] (i < modes.size()).
std::string mode_label(const Scenario& scenario, std::size_t i);

}  // namespace hstsim
