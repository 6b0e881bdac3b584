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

/// A run compared with the primary one (a comparison's second and later runs): the columns of
/// the panels that draw every run (error, speed_error, force), on its own time column (a run that
/// diverged ends early). A column has t's length, or is empty when not recorded.
struct ComparedTrack {
  std::string name;        // the run's name in the comparison, e.g. "pid"
  std::vector<double> t;   // s, non-decreasing
  std::vector<double> e;   // m
  std::vector<double> ev;  // m/s
  std::vector<double> F;   // N
  double diverged_at = std::numeric_limits<double>::quiet_NaN();  // s; NaN: it did not
};

/// Columns of one run sharing the time column `t`: every step (hstsim snapshot) or decimated
/// (the server's history store). A column has t's length, or is empty when it was not recorded
/// (a producer may record only what its panels read, see track_panel_columns); a series of an
/// empty column is drawn as "no data".
struct TrackColumns {
  std::vector<double> t;             // s, non-decreasing
  std::vector<double> x;             // m, train position x1
  std::vector<double> xm;            // m, reference position
  std::vector<double> e;             // m, x - xm
  std::vector<double> ev;            // m/s, v - vm
  std::vector<double> F;             // N, total traction delivered by all motors
  std::vector<double> nu0;           // N, the control law's per-motor command
  std::vector<double> healthy_true;  // motors, k_nu: motors following the command
  std::vector<double> healthy_est;   // motors, 1 / rho_knu estimate; NaN without failure compensation
  std::vector<Interval> intervals;   // modes, faults and instants, s
  std::string title;
  /// The line the run follows (Scenario::line); the train's position on it is x at the window's
  /// end (line_profile()).
  std::optional<LineProfile> profile;
  /// A comparison: the primary run's name and when it diverged (NaN: it did not), and the other
  /// runs, drawn beside it in the error, speed_error and force panels and named in a legend.
  /// Empty `compared`: one run, drawn as always.
  std::string run_name;
  double run_diverged_at = std::numeric_limits<double>::quiet_NaN();
  std::vector<ComparedTrack> compared;

  void reserve(std::size_t n, const TrackColumnSet& which);
  /// One row of the columns in `which` (the health values only when which.health).
  void append(const StepPoint& p, const TrackColumnSet& which, double healthy_true_motors = 0.0,
              double healthy_est_motors = 0.0);
  std::size_t size() const { return t.size(); }
};

/// The figure of the panels over [from, to] (s, to > from; throws std::invalid_argument
/// otherwise). Only the samples in the window (and one on each side) are copied. Units on the
/// plot: km for positions, kN for forces, the columns' units otherwise. With a profile, the
/// train's position on it is the last recorded x at or before `to`.
/// With compared runs, the error, speed_error and force panels draw one curve per run (the
/// force panel F only, no ν₀), run i in palette colour compared_run_color(i), and the figure's
/// legend names the runs (with "diverged at T s" for one that did); the distance and healthy
/// panels draw the primary run, named in their titles. Without one of the three panels, the
/// figure is the primary run's alone, as without compared runs.
Figure build_track_figure(const TrackColumns& columns, const std::vector<TrackPanel>& panels, double from, double to);

/// The palette index of run i of a comparison (0 = the primary): the primary keeps the colour of
/// a single run's curves (0); the others skip colour 1, the reference's and ν₀'s.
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
