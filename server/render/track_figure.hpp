#pragma once
// The track plot of a run, in the spirit of the paper's Fig. 1 and Fig. 2: stacked panels over
// one time axis (position, tracking error, speed error, traction force, healthy motors), with
// the scenario's modes and faults marked. The only part of the renderer that reads engine types.

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/scenario.hpp"
#include "engine/core/simulation.hpp"
#include "server/render/figure.hpp"
#include "server/render/track_panels.hpp"

namespace hstsim::render {

/// Which columns the panels read (t always), to record no more than that.
struct TrackColumnSet {
  bool x = false, xm = false, e = false, ev = false, F = false, nu0 = false, health = false;
};
TrackColumnSet track_panel_columns(const std::vector<TrackPanel>& panels);

/// One run's columns sharing its time column `t`: every step (hstsim snapshot) or decimated (the
/// server's history store). A column has t's length, or is empty when it was not recorded (a
/// producer may record only what its panels read, see track_panel_columns); a series of an empty
/// column is drawn as "no data". A run that diverged ends early.
struct RunTrack {
  std::string name;                  // the run's name in its session, e.g. "pid"; "" for a single run
  double diverged_at = std::numeric_limits<double>::quiet_NaN();  // s; NaN: it did not
  std::vector<double> t;             // s, non-decreasing
  std::vector<double> x;             // m, train position x1
  std::vector<double> xm;            // m, reference position
  std::vector<double> e;             // m, x - xm
  std::vector<double> ev;            // m/s, v - vm
  std::vector<double> F;             // N, total traction delivered by all motors
  std::vector<double> nu0;           // N, the control law's per-motor command
  std::vector<double> healthy_true;  // motors, k_nu: motors following the command
  std::vector<double> healthy_est;   // motors, 1 / rho_knu estimate; NaN without failure compensation
  /// A plugin law's diagnostic channels (named as its declaration, trace.csv's diag_<name>), each
  /// of t's length, in the law's own units; none for every other law.
  struct Diagnostic {
    std::string name;
    std::vector<double> v;
  };
  std::vector<Diagnostic> diagnostics;

  void reserve(std::size_t n, const TrackColumnSet& which);
  /// One row of the columns in `which` (the health values only when which.health).
  void append(const StepPoint& p, const TrackColumnSet& which, double healthy_true_motors = 0.0,
              double healthy_est_motors = 0.0);
  std::size_t size() const { return t.size(); }
};

/// What a figure draws of a session: a shared header (title, modes and faults, line) and one
/// track per run, runs[0..N), N >= 1. Run 0 is the display's: the distance and healthy panels,
/// the mode bands and the train on the line are its; the error, speed_error and force panels
/// draw every run when there is more than one.
struct SessionTrack {
  std::string title;
  std::vector<Interval> intervals;  // modes, faults and instants, s
  /// The line the runs follow (Scenario::line); the train's position on it is run 0's x at the
  /// window's end (line_profile()).
  std::optional<LineProfile> profile;
  std::vector<RunTrack> runs;
};

/// The figure of the panels over [from, to] (s, to > from; throws std::invalid_argument
/// otherwise; a session with no run is a std::invalid_argument too). Only the samples in the
/// window (and one on each side) are copied. Units on the plot: km for positions, kN for forces,
/// the columns' units otherwise. With a profile, the train's position on it is run 0's last
/// recorded x at or before `to`.
/// With more than one run, the error, speed_error and force panels draw one curve per run (the
/// force panel F only, no ν₀), run i in palette colour compared_run_color(i), and the figure's
/// legend names the runs (with "diverged at T s" for one that did); the distance and healthy
/// panels draw run 0, named in their titles. Without one of the three panels, the figure is run
/// 0's alone, as a single run's.
/// After the panels asked for comes one panel per diagnostic channel of each drawn run whose law
/// declares any ("diag_s", named for its run in a comparison), in the run's colour: a run
/// without channels gets exactly the figure it always had.
Figure build_track_figure(const SessionTrack& session, const std::vector<TrackPanel>& panels, double from, double to);

/// The palette index of run i of a session: run 0 keeps the colour of a single run's curves (0);
/// the others skip colour 1, the reference's and ν₀'s.
inline int compared_run_color(std::size_t run) { return run == 0 ? 0 : static_cast<int>(run) + 1; }

/// The scenario's modes over [0, end) and its faults (clipped to `end`, s), as intervals.
/// A mode is named by what differs from the first mode: "tunnel" (larger quadratic resistance
/// c: the paper's tunnel section), "slope" (theta != 0), "curve" (D != 0), "load" (another
/// mass), e.g. "M3: slope+curve"; the first mode is plain "M1". A fault is named by its motor
/// and kind, e.g. "motor 1: stuck at 200 kN", "motor 3: 50 % effective".
/// `faults`: the scenario's, or Simulation::faults() after a run to include those injected while
/// it ran.
/// Modes by position start where the train gets there, so their stretches of time are the run's:
/// `t` and `x` are its recorded times and positions (x empty when not recorded: then such a
/// scenario gets no mode bands). A mode's band starts at the first recorded sample in its region
/// (so it is as exact as the recording's spacing) and the last band ends at the last sample.
std::vector<Interval> scenario_intervals(const Scenario& scenario, const std::vector<FaultSpec>& faults, double end,
                                         const std::vector<double>& t = {}, const std::vector<double>& x = {});
inline std::vector<Interval> scenario_intervals(const Scenario& scenario, double end, const std::vector<double>& t = {},
                                                const std::vector<double>& x = {}) {
  return scenario_intervals(scenario, scenario.faults, end, t, x);
}

/// Whether the scenario has modes by position (whose bands need the recorded x).
bool has_position_modes(const Scenario& scenario);

/// Whether a recording of this scenario needs x whatever its panels: for the bands of modes by
/// position and for the train on the line profile.
bool needs_positions(const Scenario& scenario);

/// The profile strip of a line: its sections and stations in km and km/h (the train's position
/// is filled in by build_track_figure).
LineProfile line_profile(const LineSpec& line);

}  // namespace hstsim::render
