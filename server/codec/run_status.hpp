#pragma once
// The one spelling of a run's status in every output: GET /api/state and the WebSocket "state",
// metrics.json of `hstsim run`, and the dashboard. "ok" while the run can go on (running or
// paused: that is the separate "running" flag of the state), "finished" at its duration,
// "diverged" when it was stopped by a non-finite or over-limit value.

#include "engine/core/enum_table.hpp"
#include "engine/core/simulation.hpp"

namespace hstsim::codec {

inline constexpr EnumNames<RunState, 3> kRunStatuses{
    "run status", {"ok", "finished", "diverged"}, {RunState::running, RunState::finished, RunState::diverged}};
inline const char* run_status_name(RunState s) { return kRunStatuses.name_of(s); }

}  // namespace hstsim::codec
