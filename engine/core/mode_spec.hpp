#pragma once
// One operating mode of the train, (9)-(10): the resistance, slope and curvature that hold in a
// region of the run (engine/MODEL.md, "Modes"). A header of its own so that a line
// (line_spec.hpp) can carry the train's base mode without the whole scenario.

#include <array>
#include <cmath>
#include <numbers>
#include <optional>

namespace hstsim {

/// Indices of the parameters that may enter a mode through a ramp indicator Psi of (6).
enum class RampedParam { a = 0, b = 1, c = 2, theta = 3, D = 4 };
inline constexpr int kRampedParams = 5;

/// One piecewise-constant operating mode (9)-(10). It starts at a time (`from`) or where the
/// train's position reaches `at_position`: the region Omega_i of (6) in x (engine/MODEL.md,
/// "Modes"). The active mode is the last one in the list whose start holds: t >= from for a time
/// mode (for good), x >= at_position for a position mode (while it holds: a train that rolls back
/// over the start leaves the region again). mode_regions.hpp evaluates this.
struct ModeSpec {
  double from = 0.0;       // s; 0 and unused for a position mode
  double mass = 0.0;       // kg, 0 = TrainSpec::mass (mode_mass())
  double a = 0.0;          // m/s^2, rolling resistance per unit mass
  double b = 0.0;          // 1/s, linear resistance per unit mass
  double c = 0.0;          // 1/m, quadratic resistance per unit mass
  double theta_deg = 0.0;  // deg, slope angle; vartheta = sin(theta)
  double D = 0.0;          // -, degree of curvature; force kCurvature D per unit mass (3)
  /// Per parameter, the length of its ramp Psi in (0, 1] (0 = a 0-1 step): s for a time mode,
  /// chi = (t - from) / ramp; m for a position mode, chi = (x - at_position) / ramp (a train
  /// entering a slope over its own length).
  std::array<double, kRampedParams> ramp{};
  std::optional<double> at_position;  // m; set: the mode starts by position, not by time
  bool operator==(const ModeSpec&) const = default;
};

/// vartheta = sin(theta) of (2), the grade per unit g of a mode.
inline double mode_vartheta(const ModeSpec& mode) { return std::sin(mode.theta_deg * std::numbers::pi / 180.0); }

/// The default single mode: the paper's resistance coefficients of Section VIII (a, b, c of (2)
/// per unit mass, 400 t train), level and straight track.
inline ModeSpec paper_mode() { return ModeSpec{0.0, 0.0, 8.63e-3, 7.295e-6, 1.12e-6, 0.0, 0.0, {}, std::nullopt}; }

}  // namespace hstsim
