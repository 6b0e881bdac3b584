#pragma once
// The reference an automatic train operation drives on a line (engine/MODEL.md, "Lines"): from
// the speed limits and the stops, x_m(t) as a list of the raised-cosine transitions that
// ReferenceProfile evaluates (no evaluator of its own, so the presets are untouched).
//
// A transition by dv over T has peak acceleration 2 |dv| / T and peak jerk 2 pi |dv| / T^2, so it
// takes T = max(2 |dv| / a_max, sqrt(2 pi |dv| / j_max)) and covers (v0 + v1) T / 2 metres. Between
// two stops the head's positions are cut into blocks of constant cap (the limit under the whole
// train, less the margin); each block gets one cruise level, a rise into a block starts where the
// block starts, a fall out of it ends where it ends, so the speed at the head never exceeds the
// cap of the block it is in. A block too short for its transitions gets the highest level it has
// room for (bisection); a stop is the last fall of a run, ending exactly at the station.

#include <vector>

#include "engine/core/line_spec.hpp"
#include "engine/core/reference_profile.hpp"

namespace hstsim {

/// Head positions [from, to) where the reference's speed may reach `limit`: the lowest speed
/// limit anywhere under the train (head at x, tail at x - length, so a raise waits until the tail
/// has cleared the restriction), less the driving margin.
struct SpeedCap {
  double from = 0.0;   // m
  double to = 0.0;     // m
  double limit = 0.0;  // m/s
  bool operator==(const SpeedCap&) const = default;
};

/// The caps over the whole line, sorted and contiguous, adjacent caps different. `line` valid.
std::vector<SpeedCap> head_speed_caps(const LineSpec& line, double train_length);

/// The length [s] of a raised-cosine transition by dv [m/s] within the acceleration [m/s^2] and
/// jerk [m/s^3] limits.
double transition_duration(double dv, double max_acceleration, double max_jerk);

struct PlannedReference {
  ReferenceSpec reference;
  std::vector<double> arrivals;    // s, per station (origin: 0)
  std::vector<double> departures;  // s, per station (terminus: +inf)
};

/// The reference from the first station to the last under `caps`: at rest at x0 = the first
/// station for its dwell, then run by run, at rest at each station for its dwell, at rest at
/// the terminus for good. `stations` sorted and inside the caps. A block that still does not fit
/// after `sweeps_before_merging` sweeps of the level solve is merged with its higher neighbour
/// (engine/MODEL.md, "Lines"; tests lower it to exercise the merge, which real lines never reach).
PlannedReference plan_reference(const std::vector<SpeedCap>& caps, const std::vector<LineStation>& stations,
                                const DrivingSpec& driving, int sweeps_before_merging = 64);

}  // namespace hstsim
