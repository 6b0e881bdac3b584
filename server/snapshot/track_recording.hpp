#pragma once
// The recording behind `hstsim snapshot`: a session run headless to the end of a time window,
// keeping every step in the window (2,000,001 samples per column for a 2000 s preset at
// dt = 1 ms) and only the columns the panels read.

#include <string>
#include <vector>

#include "engine/core/simulation.hpp"
#include "engine/runtime/runner_command.hpp"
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

/// A comparison's runs recorded over the window: the first as record_track records a single
/// run (its columns are the primary's, named runs[0].name), the others' error, speed error and
/// force (only those of `panels`) as its compared tracks. The runs are stepped in lockstep as a
/// live comparison's are, and each trace is the one the run has by itself (what `hstsim run`
/// writes for it).
/// When no panel draws every run (none of error, speed_error, force), only the first is run.
struct ComparisonRecording {
  TrackRecording primary;         // columns.compared: runs 1..
  std::vector<SimStatus> status;  // per run recorded, in the list's order
};
ComparisonRecording record_comparison(const std::vector<runtime::CompareRun>& runs, const std::vector<render::TrackPanel>& panels,
                                      double from, double to);

}  // namespace hstsim::snapshot
