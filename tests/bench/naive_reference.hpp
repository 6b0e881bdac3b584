#pragma once
// A naive, independent transcription of the closed loop of engine/MODEL.md: every estimate of
// every mode in one std::vector state, the configuration looked up by searching the scenario's
// lists in every stage, every signal evaluated with libm, a fresh vector per RK4 stage. It shares
// with the engine only the scenario types and the rules that fill in a scenario's unset settings
// (effective_controller, design_bounds); its equations, constants (g, 0.004) and fallbacks are
// its own, on purpose. Two uses: the speed reference the engine's ratio (tests/bench/RESULTS.md)
// is measured against, and a cross-check that the engine computes the same trajectory.
//
// Supports what the paper presets use: modes with ramps, disturbance pieces with known or
// unknown bounds, force faults with unparameterizable terms, Theorems 1-5.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <vector>

#include "engine/core/reference_profile.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim::bench {

struct NaiveResult {
  std::uint64_t steps = 0;
  double max_abs_e_after_100s = 0.0;  // m
  double final_e = 0.0;               // m
  std::vector<double> e_at_seconds;   // e at t = 0, 1, 2, ... s
};

inline NaiveResult naive_run(const Scenario& sc) {
  const ControllerSpec c = effective_controller(sc);
  const int n_modes = static_cast<int>(sc.modes.size());
  const int n_xi = c.failure_compensation ? static_cast<int>(c.basis.size()) + 1 : 0;
  const int n_dist = static_cast<int>(sc.disturbance.size());
  const int i_rho_knu = 2 + 6 * n_modes, i_xi = i_rho_knu + 1, i_lambda = i_xi + n_xi;
  const int n = i_lambda + n_dist;
  const int motors = sc.train.motors;
  const double g = 9.81;
  const ReferenceProfile ref(sc.reference);

  const DesignBounds b = design_bounds(sc, c);
  auto mass_of = [&](int i) { return sc.modes[i].mass > 0 ? sc.modes[i].mass : sc.train.mass; };
  auto mode_at = [&](double t) {
    int i = 0;
    for (int k = 0; k < n_modes; ++k)
      if (sc.modes[k].from <= t) i = k;
    return i;
  };
  auto failed_at = [&](int motor, double t) {
    for (const FaultSpec& f : sc.faults)
      if (f.motor == motor && f.from <= t && t < f.to) return &f;
    return static_cast<const FaultSpec*>(nullptr);
  };
  int healthy0 = 0;
  for (int j = 1; j <= motors; ++j) healthy0 += failed_at(j, 0.0) ? 0 : 1;

  // Initial estimates: a fraction of the truth at t = 0.
  std::vector<double> y(n, 0.0);
  y[0] = sc.initial.x;
  y[1] = sc.initial.v;
  const double r0 = sc.initial.estimate_ratio;
  for (int i = 0; i < n_modes; ++i) {
    const ModeSpec& m = sc.modes[i];
    double* e = &y[2 + 6 * i];
    e[0] = r0 * m.a;
    e[1] = r0 * m.b;
    e[2] = r0 * m.c;
    e[3] = r0 * std::sin(m.theta_deg * std::numbers::pi / 180.0);
    e[4] = r0 * m.D;
    e[5] = r0 * mass_of(i) / (c.failure_compensation ? healthy0 : motors * 1.0 / motors);
  }
  if (c.failure_compensation) y[i_rho_knu] = r0 / healthy0;
  for (int j = 0; j < n_dist; ++j) y[i_lambda + j] = r0 * sc.disturbance[j].signal.bound() / mass_of(mode_at(sc.disturbance[j].from));

  // f(t, y) with the configuration of the interval containing t_cfg (the step's midpoint).
  std::function<std::vector<double>(double, double, const std::vector<double>&)> f =
      [&](double t, double t_cfg, const std::vector<double>& s) {
        std::vector<double> d(n, 0.0);
        const int i = mode_at(t_cfg);
        const ModeSpec& m = sc.modes[i];
        double chi[5];
        for (int k = 0; k < 5; ++k) chi[k] = (m.ramp[k] > 0 && t_cfg < m.from + m.ramp[k]) ? (t - m.from) / m.ramp[k] : 1.0;
        const double mi = 1.0 / mass_of(i);
        const double vartheta = std::sin(m.theta_deg * std::numbers::pi / 180.0);
        const ReferencePoint r = ref.at(t_cfg < t ? std::nextafter(t, 0.0) : t);
        const double x1 = s[0], x2 = s[1];
        const double z1 = x1 - r.x, z2 = x2 + c.r1 * z1 - r.v, eta = z1 + c.r1 * (x2 - r.v) - r.a;
        const double* e = &s[2 + 6 * i];
        const double zeta = e[0] * chi[0] + e[1] * chi[1] * x2 + e[2] * chi[2] * x2 * x2 + g * e[3] * chi[3] + 0.004 * e[4] * chi[4];
        const double sw = c.switching == SwitchingKind::sign ? (z2 > 0) - (z2 < 0) : std::clamp(z2 / c.eps, -1.0, 1.0);
        double lambda = 0.0, dbar = 0.0;
        for (int j = 0; j < n_dist; ++j) {
          const DisturbanceSpec& ds = sc.disturbance[j];
          if (!(ds.from <= t_cfg && t_cfg < ds.to)) continue;
          dbar += ds.signal(t, ds.from) * mi;
          lambda += c.unknown_disturbance_bounds ? s[i_lambda + j] : ds.bound.value_or(0.0) * mi;
        }
        std::vector<double> varpi(n_xi, 1.0);
        for (int k = 1; k < n_xi; ++k) varpi[k] = c.basis[k - 1](t, 0.0);
        double xv = 0.0;
        for (int k = 0; k < n_xi; ++k) xv += s[i_xi + k] * varpi[k];
        const double nu_delta = c.nonlinear_damping ? -(c.k1 * x2 * x2 + c.k2 * std::pow(x2, 4)) * z2 : 0.0;
        const double w = nu_delta + zeta - eta - c.r2 * z2;
        double u = e[5] * w - lambda / b.rho0 * sw;
        if (c.failure_compensation) u += -s[i_rho_knu] * xv - (b.delta0 > 0 ? b.delta0 / b.rho0_knu * sw : 0.0);
        const double nu0 = c.failure_compensation ? u : u / motors;
        double F = 0.0;
        for (int j = 1; j <= motors; ++j) {
          const FaultSpec* fault = failed_at(j, t_cfg);
          if (!fault) {
            F += nu0;
          } else {
            F += fault->force(t, fault->from) + (fault->unparam.empty() ? 0.0 : fault->unparam(t, fault->from));
          }
        }
        const double db = sc.uncertainty.delta_b.empty() ? 0.0 : sc.uncertainty.delta_b(t, 0.0);
        const double dc = sc.uncertainty.delta_c.empty() ? 0.0 : sc.uncertainty.delta_c(t, 0.0);
        d[0] = x2;
        d[1] = mi * F - m.a * chi[0] - (m.b * chi[1] + db) * x2 - (m.c * chi[2] + dc) * x2 * x2 - g * vartheta * chi[3] -
               0.004 * m.D * chi[4] + dbar;
        const AdaptationGains& G = c.gains;
        double* de = &d[2 + 6 * i];
        de[0] = -G.a * z2 * chi[0];
        de[1] = -G.b * z2 * chi[1] * x2;
        de[2] = -G.c * z2 * chi[2] * x2 * x2;
        de[3] = -G.theta * z2 * chi[3] * g;
        de[4] = -0.004 * G.D * z2 * chi[4];
        de[5] = -*G.rho * z2 * w;
        if (c.failure_compensation) {
          d[i_rho_knu] = *G.rho_knu * z2 * xv;
          for (int k = 0; k < n_xi; ++k) d[i_xi + k] = *G.xi * z2 * varpi[k];
        }
        if (c.unknown_disturbance_bounds)
          for (int j = 0; j < n_dist; ++j)
            if (sc.disturbance[j].from <= t_cfg && t_cfg < sc.disturbance[j].to) d[i_lambda + j] = G.lambda * z2 * sw;
        return d;
      };

  // Every switching instant, sorted.
  std::vector<double> bps;
  for (const ModeSpec& m : sc.modes) {
    bps.push_back(m.from);
    for (double r : m.ramp)
      if (r > 0) bps.push_back(m.from + r);
  }
  for (const DisturbanceSpec& d : sc.disturbance) bps.insert(bps.end(), {d.from, d.to});
  for (const FaultSpec& fl : sc.faults) bps.insert(bps.end(), {fl.from, fl.to});
  for (double t : ref.breakpoints()) bps.push_back(t);
  bps.push_back(sc.duration);
  std::sort(bps.begin(), bps.end());

  NaiveResult out;
  double t = 0.0;
  std::int64_t k = 0;
  std::size_t next_bp = 0;
  const double tol = 1e-9 * sc.dt;
  auto axpy = [&](const std::vector<double>& a, double h, const std::vector<double>& x) {
    std::vector<double> r(a.size());
    for (std::size_t q = 0; q < a.size(); ++q) r[q] = a[q] + h * x[q];
    return r;
  };
  out.e_at_seconds.push_back(y[0] - ref.at(0).x);
  while (t < sc.duration - tol) {
    while (next_bp < bps.size() && bps[next_bp] <= t + tol) ++next_bp;
    const double t_grid = (k + 1) * sc.dt;
    double t_next = t_grid;
    if (next_bp < bps.size() && bps[next_bp] <= t_grid + tol) {
      t_next = bps[next_bp];
      if (bps[next_bp] >= t_grid - tol) ++k;
    } else {
      ++k;
    }
    const double h = t_next - t;
    const double tc = t + 0.5 * h;
    const std::vector<double> k1 = f(t, tc, y);
    const std::vector<double> k2 = f(t + 0.5 * h, tc, axpy(y, 0.5 * h, k1));
    const std::vector<double> k3 = f(t + 0.5 * h, tc, axpy(y, 0.5 * h, k2));
    const std::vector<double> k4 = f(t_next, tc, axpy(y, h, k3));
    for (int q = 0; q < n; ++q) y[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
    t = t_next;
    ++out.steps;
    const double e = y[0] - ref.at(t).x;
    if (t >= 100.0) out.max_abs_e_after_100s = std::max(out.max_abs_e_after_100s, std::abs(e));
    if (std::abs(t - std::round(t)) < tol) out.e_at_seconds.push_back(e);
    out.final_e = e;
  }
  return out;
}

}  // namespace hstsim::bench
