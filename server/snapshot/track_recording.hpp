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

/// A session recorded over a window: what the figure draws, and each recorded run's status
/// (finished at or after the window's end, or diverged: then it ends there, marked).
struct SessionRecording {
  render::SessionTrack track;     // run 0's modes and every fault (scheduled ones too)
  std::vector<SimStatus> status;  // per run recorded, in the session's order
};

/// A session's runs (one: a single run, as `hstsim run` has it; more: a comparison) stepped in
/// lockstep as a live session's are until each stands at or past `to` (s) or ends, recording
/// from the last step before `from` on, so that the curves reach the window's left edge. Each
/// run's recording is the one it has by itself (what `hstsim run` writes for it). Run 0 records
/// the columns of `panels`; the others only those of the panels that draw every run (error,
/// speed_error, force), and when `panels` has none of them only run 0 is run.
/// `runs` must not be empty (std::invalid_argument); a single run's name may be "".
SessionRecording record_session(const std::vector<runtime::CompareRun>& runs, const std::vector<render::TrackPanel>& panels,
                                double from, double to);

}  // namespace hstsim::snapshot
