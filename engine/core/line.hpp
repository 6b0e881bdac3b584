#pragma once
// What a line becomes (engine/MODEL.md, "Lines"): modes by position for its gradients, curves and
// tunnels, and the reference x_m(t) an automatic train operation drives from its speed limits
// and stops. No I/O: the codec reads a line file into a LineSpec and calls apply_line().

#include <numbers>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/line_reference.hpp"
#include "engine/core/line_spec.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim {

/// Degrees of curvature per unit curvature [deg m]: D is the angle a 100 ft (30.48 m) arc turns
/// through, D = 30.48 m / R in radians = 1746.4 / R[m] in degrees. With (3)'s 0.004 m/s^2 per
/// degree the curve resistance is 6.99 / R[m] m/s^2 = 712 / R[m] N/kN (engine/MODEL.md, "Lines").
inline constexpr double kDegreesPerCurvature = 30.48 * 180.0 / std::numbers::pi;

/// The slope angle [deg] of a gradient [per mille]: theta = atan(g / 1000).
inline double gradient_theta_deg(double gradient_permille) {
  return std::atan(gradient_permille / 1000.0) * 180.0 / std::numbers::pi;
}

/// The degree of curvature D [-] of (3) for a curvature [1/m].
inline double curvature_degree(double curvature) { return kDegreesPerCurvature * std::abs(curvature); }

/// What a line turns into.
struct LineExpansion {
  /// Mode 0 from t = 0 with the first section's track, then one mode by position per run of
  /// sections with equal gradient, curvature and tunnel (line_modes()).
  std::vector<ModeSpec> modes;
  ReferenceSpec reference;                 // raised-cosine transitions, x0 = the first station
  double arrival_time = 0.0;               // s, the reference stands at the terminus from here on
  std::vector<double> station_arrivals;    // s, per station: when the reference stops there (origin: 0)
  std::vector<double> station_departures;  // s, per station: when it leaves (terminus: +inf)
};

/// Every rule the line breaks (check_line_rules(), and the base train's), with paths under
/// "line." in SI units ("line.sections[3].to"); empty = valid.
std::vector<Error> check_line(const LineSpec& line);

/// The line's modes: the base resistance a, b, mass of line.base; c times tunnel_drag_factor in
/// a tunnel; theta from the gradient, D from the curvature; the parameters that change at a run's
/// start ramp in over the train's length (clipped to the run) where the indicator's rise from 0
/// is closer to the track than a step (engine/MODEL.md, "Lines"). `line` must be valid.
std::vector<ModeSpec> line_modes(const LineSpec& line, const TrainSpec& train);

/// The line turned into modes and a reference for `train`; throws Refusal naming the field
/// on a bad line.
LineExpansion expand_line(const LineSpec& line, const TrainSpec& train);

/// Replaces scenario.modes and scenario.reference by what expand_line() makes of scenario.line,
/// places the train at the first station (initial.x) and, unless the file gave a duration, sets
/// duration to the arrival at the terminus + 60 s. Throws Refusal on a bad line; the
/// scenario is unchanged then.
void apply_line(Scenario& scenario, bool duration_given);

}  // namespace hstsim
