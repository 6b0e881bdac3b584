#pragma once
// What stays fixed between two consecutive known switching instants: the active mode, the
// active disturbance pieces and faults, the reference piece. The simulation rebuilds it at
// every breakpoint, so that a step never straddles a switch and the right-hand side never
// searches lists.

#include <array>
#include <vector>

#include "engine/core/reference_profile.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim {

struct ActiveDisturbance {
  const Signal* signal;
  double from;  // s, origin of exp_rise terms
};

/// A failed motor whose output does not follow the command: Fbar(t) + deltabar(t), or a
/// locked value + deltabar(t). Effectiveness faults only contribute their deltabar here.
struct ActiveFaultForce {
  const Signal* force;    // null for effectiveness / lock-in-place
  const Signal* unparam;  // may be empty
  double from;            // s
};

struct Segment {
  double t_begin = 0.0;  // s

  // Truth of the active mode i, the constants of (9)-(10).
  int mode = 0;
  double m = 0.0;  // 1/kg, m_i = 1 / M_i
  double a = 0.0, b = 0.0, c = 0.0, vartheta = 0.0, D = 0.0;
  double mode_from = 0.0;                   // s
  std::array<double, kRampedParams> ramp{}; // s or m, > 0 while the parameter is still ramping
  // A position mode (ModeSpec::at_position): its ramps are functions of x, and the segment holds
  // while x stays within [x_lo, x_hi) (ModeRegions::window; infinite without position modes).
  bool ramp_by_position = false;
  double mode_at = 0.0;  // m, the position mode's start
  double x_lo = -kInf, x_hi = kInf;  // m

  /// The indicator chi of parameter k of the active mode (6) at time t and position x: 1 once the
  /// parameter has entered, its ramp Psi in (0, 1] while it enters, (t - from) / ramp for a time
  /// mode, (x - at_position) / ramp for a position mode.
  double indicator(int k, double t, double x) const {
    if (!(ramp[k] > 0.0)) return 1.0;
    return ramp_by_position ? (x - mode_at) / ramp[k] : (t - mode_from) / ramp[k];
  }
  /// Whether a step must watch the position for the end of this segment.
  bool watches_position() const { return x_lo > -kInf || x_hi < kInf; }

  ReferenceProfile::Piece reference;

  std::vector<ActiveDisturbance> disturbance;
  double lambda_known = 0.0;       // m/s^2, sum of the known bounds of the active pieces / M_i
  std::vector<int> lambda_index;   // active disturbance pieces (indices into the scenario list)

  // Actuators: F = k_cmd clamp(nu0) + locked_force + sum of the active fault forces.
  double k_cmd = 0.0;         // -, motors receiving the command, weighted by effectiveness
  double locked_force = 0.0;  // N
  std::vector<ActiveFaultForce> fault_forces;
  std::vector<int> motor_fault;  // per motor (0-based): index into the run's faults, or -1

  /// The command's effective gain g: k_nu for the per-motor laws (Theorems 2-5), k_nu / n for
  /// Theorem 1's total force (spread over the n motors) and the baselines.
  double command_gain(const ControllerSpec& controller, int motors) const {
    return controller.failure_compensation ? k_cmd : k_cmd / motors;
  }
};

}  // namespace hstsim
