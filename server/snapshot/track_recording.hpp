#pragma once
// The recording behind `hstsim snapshot`: a scenario run headless to the end of a time window,
// keeping every step in the window (2,000,001 samples per column for a 2000 s preset at
// dt = 1 ms) and only the columns the panels read.

#include <vector>

#include "engine/core/simulation.hpp"
#include "server/render/track_figure.hpp"

namespace hstsim::snapshot {

/// Recording costs 8 bytes per step and column (24 for distance,error; 80 for all five panels);
/// a window of more steps than this is refused (by the command line) rather than exhausting memory.
inline constexpr double kMaxRecordedSteps = 50e6;

struct TrackRecording {
  render::TrackColumns columns;  // with the scenario's modes and every fault (scheduled ones too)
  SimStatus status;              // finished (at or after `to`), or diverged: then marked "diverged"
};

/// Runs `scenario` (valid) until the first step at or past `to` (s) or its end, recording from the
/// last step before `from` on, so that the curves reach the window's left edge.
TrackRecording record_track(const Scenario& scenario, const std::vector<render::TrackPanel>& panels, double from, double to);

}  // namespace hstsim::snapshot
