#pragma once
// The closed loop's right-hand side: plant (7)-(8)/(59), actuator bank (13)/(17) and the
// controller family of Theorems 1-5 with its adaptive laws, as one f(t, y) for RK4.
//
// Time model. The adaptive estimates are part of the RK4 state and the control law is evaluated
// in every stage, as in the paper's continuous-time theorems (SamplingKind::continuous, the
// default and how the reference figures of MODEL.md were made). sgn(z2) is evaluated per stage
// as well, with sgn(0) = 0; within a step it may flip, which is RK4's reading of the Filippov
// solution the paper refers to. With SamplingKind::zoh the control nu0 is computed once at the
// start of the step and held over the stages, as an onboard computer with period dt would do;
// the estimator ODEs still see every stage. In both cases everything discrete (mode, indicator
// configuration, active faults, active disturbance pieces) is held fixed within a step because
// steps land on every known switching instant (Simulation).

#include <array>

#include "engine/core/rk4.hpp"
#include "engine/core/scenario.hpp"
#include "engine/core/segment.hpp"

namespace hstsim {

/// Positions of the quantities inside the integrator's state vector. Only what can change within
/// a segment is integrated: x1, x2, the active mode's estimates, the failure estimates and the
/// bound estimates of the active disturbance pieces (inactive estimates have zero derivative).
struct StateLayout {
  static constexpr int x1 = 0, x2 = 1;
  // adaptive / fixed gain: a, b, c, vartheta, D, rho of the active mode
  static constexpr int est = 2;
  static constexpr int rho_knu = 8;
  static constexpr int xi = 9;
  // pid
  static constexpr int pid_integral = 2;
  int n_xi = 0;      // size of varpi (0 without failure compensation)
  int lambda = 0;    // first active lambda estimate
  int n_lambda = 0;  // number of active lambda estimates
  int size = 2;
};

/// Time signals at one instant, shared by every stage that runs at that instant.
struct Exogenous {
  double t = 0.0;
  ReferencePoint ref;
  std::array<double, kRampedParams> chi{};  // indicators of a, b, c, vartheta, D in the active mode
  double dbar = 0.0;         // m/s^2, true disturbance per unit mass
  double fault_force = 0.0;  // N, failed motors' forces that do not follow the command
  std::array<double, 9> varpi{};  // [1, f_1(t), ...]
  double delta_b = 0.0, delta_c = 0.0;  // 1/s, 1/m
};

/// What one evaluation reports besides the derivative.
struct StageOutputs {
  double z1 = 0.0;   // m, (18): x1 - xm
  double z2 = 0.0;   // m/s, (19)
  double nu0 = 0.0;  // N, per-motor command
  double F = 0.0;    // N, total traction force (12)
};

class ClosedLoop {
 public:
  ClosedLoop(const Scenario& scenario, const DesignBounds& bounds);

  /// Rebinds to a new segment; `initial` holds theta(0) in this segment's layout (sigma-mod).
  void set_segment(const Segment* segment, const StateLayout& layout, const StateVector& initial);
  void set_bounds(const DesignBounds& bounds) { bounds_ = bounds; }
  const StateLayout& layout() const { return layout_; }

  /// dy = f(t, y). With `held_nu0` set, the control uses it instead of evaluating the law (zoh).
  void eval(double t, const StateVector& y, StateVector& dy, StageOutputs& out,
            const double* held_nu0 = nullptr);

  /// The per-motor command the law asks for at (t, y), before the actuators.
  double command(double t, const StateVector& y);

  const Exogenous& exogenous(double t);
  void invalidate_cache() { cache_[0].t = cache_[1].t = kNaNTime; }

  /// Actuator saturation of one motor's command (beyond the paper; identity by default).
  double clamp_command(double nu0) const;

 private:
  static constexpr double kNaNTime = -1.0e300;
  void compute_exogenous(double t, Exogenous& ex) const;

  const Scenario& sc_;
  DesignBounds bounds_;
  const Segment* seg_ = nullptr;
  StateLayout layout_;
  StateVector theta0_;
  std::array<Exogenous, 2> cache_;
  int cache_next_ = 0;
};

}  // namespace hstsim
