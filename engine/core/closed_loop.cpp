#include "engine/core/closed_loop.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine/core/train_dynamics.hpp"

namespace hstsim {

namespace {

inline double sgn(double v) { return (v > 0.0) - (v < 0.0); }

}  // namespace

ClosedLoop::ClosedLoop(const Scenario& scenario, const DesignBounds& bounds) : sc_(scenario), bounds_(bounds) {
  invalidate_cache();
}

void ClosedLoop::set_segment(const Segment* segment, const StateLayout& layout, const StateVector& initial) {
  seg_ = segment;
  layout_ = layout;
  theta0_ = initial;
  invalidate_cache();
}

double ClosedLoop::clamp_command(double nu0) const {
  const double lim = sc_.train.max_motor_force;
  return std::clamp(nu0, -lim, lim);
}

const Exogenous& ClosedLoop::exogenous(double t) {
  if (cache_[0].t == t) return cache_[0];
  if (cache_[1].t == t) return cache_[1];
  // Stages run at t, t + h/2, t + h/2, t + h: overwriting alternately keeps the two live times.
  Exogenous& slot = cache_[cache_next_];
  cache_next_ ^= 1;
  compute_exogenous(t, slot);
  return slot;
}

void ClosedLoop::compute_exogenous(double t, Exogenous& ex) const {
  const Segment& s = *seg_;
  ex.t = t;
  ex.ref = ReferenceProfile::eval(s.reference, t);
  // Indicators (6): 1 in the active mode, or the known ramp Psi while the parameter enters.
  for (int k = 0; k < kRampedParams; ++k) ex.chi[k] = s.ramp[k] > 0.0 ? (t - s.mode_from) / s.ramp[k] : 1.0;
  double d = 0.0;
  for (const ActiveDisturbance& piece : s.disturbance) d += (*piece.signal)(t, piece.from);
  ex.dbar = d * s.m;
  double f = 0.0;
  for (const ActiveFaultForce& ff : s.fault_forces) {
    if (ff.force) f += (*ff.force)(t, ff.from);
    if (ff.unparam) f += (*ff.unparam)(t, ff.from);
  }
  ex.fault_force = f;
  if (layout_.n_xi > 0) {
    ex.varpi[0] = 1.0;
    for (int k = 1; k < layout_.n_xi; ++k) ex.varpi[k] = sc_.controller.basis[k - 1](t, 0.0);
  }
  ex.delta_b = sc_.uncertainty.delta_b.empty() ? 0.0 : sc_.uncertainty.delta_b(t, 0.0);
  ex.delta_c = sc_.uncertainty.delta_c.empty() ? 0.0 : sc_.uncertainty.delta_c(t, 0.0);
}

double ClosedLoop::command(double t, const StateVector& y) {
  StateVector dy(y.size());
  StageOutputs out;
  eval(t, y, dy, out);
  return out.nu0;
}

void ClosedLoop::eval(double t, const StateVector& y, StateVector& dy, StageOutputs& out, const double* held_nu0) {
  const Segment& s = *seg_;
  const ControllerSpec& c = sc_.controller;
  const Exogenous& ex = exogenous(t);
  const StateLayout& L = layout_;
  dy.resize(y.size());

  const double x1 = y[L.x1];
  const double x2 = y[L.x2];
  // Backstepping errors (18), (19), (21), (32).
  const double z1 = x1 - ex.ref.x;
  const double z2 = x2 + c.r1 * z1 - ex.ref.v;
  const double eta = z1 + c.r1 * (x2 - ex.ref.v) - ex.ref.a;

  double nu0 = 0.0;
  if (c.kind == ControllerKind::pid) {
    // Baseline: PID on e = xm - x, total force spread over the n motors.
    const double e = -z1;
    const double e_dot = ex.ref.v - x2;
    const double u = c.kp * e + c.ki * y[L.pid_integral] + c.kd * e_dot;
    nu0 = held_nu0 ? *held_nu0 : u / sc_.train.motors;
    dy[L.pid_integral] = e;
  } else {
    const double* est = y.data() + L.est;
    const double ah = est[0], bh = est[1], ch = est[2], vh = est[3], Dh = est[4], rho_h = est[5];
    const double x2sq = x2 * x2;
    // (33)
    const double zeta = ah * ex.chi[0] + bh * ex.chi[1] * x2 + ch * ex.chi[2] * x2sq +
                        kGravity * vh * ex.chi[3] + 0.004 * Dh * ex.chi[4];
    const double sw = c.switching == SwitchingKind::sign ? sgn(z2) : std::clamp(z2 / c.eps, -1.0, 1.0);
    // Bound on |dbar| of the active pieces: known (43)/(50), or estimated by (54)/(56).
    double lambda = s.lambda_known;
    if (c.unknown_disturbance_bounds) {
      lambda = 0.0;
      for (int j = 0; j < L.n_lambda; ++j) lambda += y[L.lambda + j];
    }
    const double nu_d = -lambda / bounds_.rho0 * sw;
    // (62) nonlinear damping, Theorem 5.
    const double nu_delta = c.nonlinear_damping ? -(c.k1 * x2sq + c.k2 * x2sq * x2sq) * z2 : 0.0;
    const double w = nu_delta + zeta - eta - c.r2 * z2;
    double xi_varpi = 0.0;
    for (int k = 0; k < L.n_xi; ++k) xi_varpi += y[L.xi + k] * ex.varpi[k];
    double u = rho_h * w + nu_d;
    if (c.failure_compensation) {
      // (42)/(48)/(55)/(60): cancel the estimated failed force and, (49), the bounded remainder.
      const double rho_knu_h = y[StateLayout::rho_knu];
      u += -rho_knu_h * xi_varpi;
      if (bounds_.delta0 > 0.0) u += -bounds_.delta0 / bounds_.rho0_knu * sw;
    }
    // Theorem 1's law outputs the total force; Theorems 2-5 output the per-motor command.
    nu0 = held_nu0 ? *held_nu0 : (c.failure_compensation ? u : u / sc_.train.motors);

    double* d = dy.data();
    if (c.kind == ControllerKind::adaptive) {
      const AdaptationGains& G = c.gains;
      const double lit = c.paper_signs ? -1.0 : 1.0;
      // (27)-(31)
      d[L.est + 0] = -G.a * z2 * ex.chi[0];
      d[L.est + 1] = -G.b * z2 * ex.chi[1] * x2;
      d[L.est + 2] = -G.c * z2 * ex.chi[2] * x2sq;
      d[L.est + 3] = -G.theta * z2 * ex.chi[3] * kGravity;
      d[L.est + 4] = -0.004 * G.D * z2 * ex.chi[4];
      // (37)/(61); the printed (61) has -nu_Delta in the bracket.
      const double w_law = c.paper_signs ? w - 2.0 * nu_delta : w;
      d[L.est + 5] = -G.rho * z2 * w_law;
      // (41), and (44) printed with a minus.
      d[StateLayout::rho_knu] = lit * G.rho_knu * z2 * xi_varpi;
      for (int k = 0; k < L.n_xi; ++k) d[L.xi + k] = G.xi * z2 * ex.varpi[k];
      // (54), printed as -Gamma z2 sgn(z2) which drives the estimate negative.
      for (int j = 0; j < L.n_lambda; ++j) d[L.lambda + j] = lit * G.lambda * z2 * sw;
      if (c.sigma > 0.0)
        for (int k = L.est; k < L.size; ++k) d[k] -= c.sigma * (y[k] - theta0_[k]);
      if (c.projection) {
        // Keep rho estimates in their intervals: stop the update that would leave them.
        const ProjectionSpec& p = *c.projection;
        const double r = y[L.est + 5];
        if ((r <= p.rho_min && d[L.est + 5] < 0) || (r >= p.rho_max && d[L.est + 5] > 0)) d[L.est + 5] = 0.0;
        const double rk = y[StateLayout::rho_knu];
        if ((rk <= p.rho_knu_min && d[StateLayout::rho_knu] < 0) || (rk >= p.rho_knu_max && d[StateLayout::rho_knu] > 0))
          d[StateLayout::rho_knu] = 0.0;
      }
    } else {
      for (int k = L.est; k < L.size; ++k) d[k] = 0.0;
    }
  }

  // Actuators (13)/(17): the motors that follow the command, the locked ones, the failed forces.
  const double F = s.k_cmd * clamp_command(nu0) + s.locked_force + ex.fault_force;
  PlantCoefficients p{s.m, s.a * ex.chi[0], s.b * ex.chi[1] + ex.delta_b, s.c * ex.chi[2] + ex.delta_c,
                      kGravity * s.vartheta * ex.chi[3], 0.004 * s.D * ex.chi[4]};
  dy[L.x1] = x2;
  dy[L.x2] = train_acceleration(p, x2, F, ex.dbar);

  out.z1 = z1;
  out.z2 = z2;
  out.nu0 = nu0;
  out.F = F;
}

}  // namespace hstsim
