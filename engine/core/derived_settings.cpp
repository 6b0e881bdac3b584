// The settings a scenario may leave unset, derived from the rest of it: one rule each, used by
// the simulation, the validation, the monitor and the codecs alike.

#include <algorithm>
#include <map>

#include "engine/core/scenario.hpp"

namespace hstsim {

namespace {

/// The failed-motor force scale the paper's failures are of (67), N.
constexpr double kFailureForceScale = 2.0e5;
/// The relative error of the rho estimates the preset gains are tuned for (engine/MODEL.md,
/// "Preset settings").
constexpr double kRhoErrorScale = 0.35;

}  // namespace

AdaptationGains scaled_gains(const ControllerSpec& c, const TrainSpec& train) {
  const double M = train.mass;
  const int n = std::max(1, train.motors);
  AdaptationGains g = c.gains;
  if (!g.rho) g.rho = 0.1 * (c.failure_compensation ? M / n : M) / (kRhoErrorScale * kRhoErrorScale);
  if (!g.xi) g.xi = 20.0 * M;
  if (!g.rho_knu) g.rho_knu = 0.5 * M / (n * kFailureForceScale * kFailureForceScale);
  return g;
}

ControllerSpec effective_controller(const Scenario& sc) {
  ControllerSpec c = sc.controller;
  c.gains = scaled_gains(c, sc.train);
  return c;
}

DesignBounds design_bounds(const Scenario& sc, const ControllerSpec& c) {
  DesignBounds b{};
  double m_largest = 0.0;
  for (const ModeSpec& m : sc.modes) m_largest = std::max(m_largest, mode_mass(m, sc.train));
  if (sc.modes.empty()) m_largest = sc.train.mass;
  b.mass_max = c.mass_max.value_or(1.1 * m_largest);
  b.max_failed = c.max_failed_motors.value_or(c.failure_compensation ? 1 : 0);
  if (c.delta0) {
    b.delta0 = *c.delta0;
  } else {
    // One term per motor that may carry an unparameterizable failure: the largest bound seen
    // on each motor, summed.
    std::map<int, double> per_motor;
    for (const FaultSpec& f : sc.faults) per_motor[f.motor] = std::max(per_motor[f.motor], f.unparam_limit());
    b.delta0 = 0.0;
    for (const auto& [motor, bound] : per_motor) b.delta0 += bound;
  }
  const int healthy_min = std::max(1, sc.train.motors - b.max_failed);
  b.rho0_knu = healthy_min;
  b.rho0 = c.failure_compensation ? healthy_min / b.mass_max : 1.0 / b.mass_max;
  return b;
}

double mode_mass_at(const Scenario& sc, double t) {
  double mass = sc.train.mass;
  for (const ModeSpec& m : sc.modes)
    if (!m.at_position && m.from <= t) mass = mode_mass(m, sc.train);
  return mass;
}

}  // namespace hstsim
