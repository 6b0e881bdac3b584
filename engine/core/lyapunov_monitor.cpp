#include "engine/core/lyapunov_monitor.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace hstsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// err^2 / (2 gamma) weighted by w, from half_inv = 1 / (2 gamma) (NaN for gamma = 0: undefined
/// unless err = 0). The history computes V2 at 100 Hz of simulated time, so no division here.
double term(double err, double half_inv, double w = 1.0) {
  if (std::isfinite(half_inv)) return w * err * err * half_inv;
  return err == 0.0 ? 0.0 : kNaN;
}

double half_inverse(double gamma) { return gamma > 0.0 ? 0.5 / gamma : kNaN; }

}  // namespace

double mode_mass_at(const Scenario& sc, double t) {
  double mass = sc.train.mass;
  for (const ModeSpec& m : sc.modes)
    if (m.from <= t) mass = m.mass > 0 ? m.mass : sc.train.mass;
  return mass;
}

double lyapunov_v2(const LyapunovInputs& in) {
  const Scenario& sc = in.scenario;
  const ControllerSpec& c = sc.controller;
  const Segment& s = in.segment;
  const Estimates& e = in.estimates;
  if (c.kind != ControllerKind::adaptive || !s.xi_representable) return kNaN;
  const AdaptationGains& G = c.gains;
  const double g = c.failure_compensation ? s.k_cmd : s.k_cmd / sc.train.motors;
  if (!(g > 0.0)) return kNaN;

  const double ia = half_inverse(G.a), ib = half_inverse(G.b), ic = half_inverse(G.c), iv = half_inverse(G.theta),
               iD = half_inverse(G.D), irho = half_inverse(G.rho);
  double v = 0.5 * in.z1 * in.z1 + 0.5 * in.z2 * in.z2;
  for (std::size_t i = 0; i < sc.modes.size(); ++i) {
    const ModeSpec& m = sc.modes[i];
    const ModeEstimates& h = e.mode[i];
    const double mi = 1.0 / (m.mass > 0 ? m.mass : sc.train.mass);
    const double vartheta = in.vartheta ? in.vartheta[i] : std::sin(m.theta_deg * std::numbers::pi / 180.0);
    v += term(m.a - h.a, ia) + term(m.b - h.b, ib) + term(m.c - h.c, ic) + term(vartheta - h.vartheta, iv) +
         term(m.D - h.D, iD);
    v += term(1.0 / (mi * g) - h.rho, irho, mi * g);
  }
  if (c.failure_compensation) {
    v += term(1.0 / g - e.rho_knu, half_inverse(G.rho_knu), s.m * g);
    const double ixi = half_inverse(G.xi);
    for (std::size_t k = 0; k < e.xi.size(); ++k) v += term(s.xi_true[k] - e.xi[k], ixi, s.m);
  }
  if (c.unknown_disturbance_bounds) {
    for (std::size_t j = 0; j < sc.disturbance.size(); ++j) {
      const DisturbanceSpec& d = sc.disturbance[j];
      const double lambda = d.signal.bound() / mode_mass_at(sc, d.from);
      v += term(lambda - e.lambda[j], half_inverse(G.lambda));
    }
  }
  return v;
}

}  // namespace hstsim
