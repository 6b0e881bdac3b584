#pragma once
// The one spelling of a run's status in every output: GET /api/state and the WebSocket "state",
// metrics.json of `hstsim run`, and the dashboard. "ok" while the run can go on (running or
// paused: that is the separate "running" flag of the state), "finished" at its duration,
// "diverged" when it was stopped by a non-finite or over-limit value.

#include "engine/core/simulation.hpp"

namespace hstsim::codec {

constexpr const char* run_status_name(RunState s) {
  switch (s) {
    case RunState::running: return "ok";
    case RunState::finished: return "finished";
    case RunState::diverged: return "diverged";
  }
  return "ok";
}

}  // namespace hstsim::codec
