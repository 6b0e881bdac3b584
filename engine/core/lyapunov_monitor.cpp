#include "engine/core/lyapunov_monitor.hpp"

#include <cmath>

namespace hstsim {

namespace {

/// err^2 / (2 gamma) weighted by w, from half_inv = 1 / (2 gamma) (NaN for gamma = 0: undefined
/// unless err = 0). The history asks for V2 at 100 Hz of simulated time, so no division here.
double term(double err, double half_inv, double w = 1.0) {
  if (std::isfinite(half_inv)) return w * err * err * half_inv;
  return err == 0.0 ? 0.0 : kNaN;
}

double half_inverse(double gamma) { return gamma > 0.0 ? 0.5 / gamma : kNaN; }

}  // namespace

LyapunovMonitor::LyapunovMonitor(const Simulation& sim) : sim_(sim) {
  for (const ModeSpec& m : sim.scenario().modes) vartheta_.push_back(mode_vartheta(m));
}

const FailedForceFit& LyapunovMonitor::fit() {
  if (fit_serial_ != sim_.segment_serial()) {
    const Segment& s = sim_.segment();
    fit_ = fit_failed_force(sim_.controller(), s, s.t_begin);
    xi_true_ = fit_.representable ? fit_.xi : std::vector<double>{};
    fit_serial_ = sim_.segment_serial();
    rebuild_terms();
  }
  return fit_;
}

const std::vector<double>& LyapunovMonitor::xi_true() {
  fit();
  return xi_true_;
}

// The same expressions as v2() had inline, in the same order, so V2 is the same to the bit.
void LyapunovMonitor::rebuild_terms() {
  const Scenario& sc = sim_.scenario();
  const ControllerSpec& c = sim_.controller();
  const Segment& s = sim_.segment();
  SegmentTerms& T = terms_;
  T.modes.clear();
  T.lambda.clear();
  const double g = s.command_gain(c, sc.train.motors);
  T.defined = c.kind == ControllerKind::adaptive && fit_.representable && g > 0.0;
  if (!T.defined) return;
  const AdaptationGains& G = c.gains;
  T.ia = half_inverse(G.a);
  T.ib = half_inverse(G.b);
  T.ic = half_inverse(G.c);
  T.iv = half_inverse(G.theta);
  T.iD = half_inverse(G.D);
  T.irho = half_inverse(*G.rho);
  for (std::size_t i = 0; i < sc.modes.size(); ++i) {
    const ModeSpec& m = sc.modes[i];
    const double mi = 1.0 / mode_mass(m, sc.train);
    T.modes.push_back({m.a, m.b, m.c, vartheta_[i], m.D, 1.0 / (mi * g), mi * g});
  }
  if (c.failure_compensation) {
    T.rho_knu = 1.0 / g;
    T.i_rho_knu = half_inverse(*G.rho_knu);
    T.w_knu = s.m * g;
    T.ixi = half_inverse(*G.xi);
    T.w_xi = s.m;
  }
  if (c.unknown_disturbance_bounds) {
    for (const DisturbanceSpec& d : sc.disturbance) T.lambda.push_back(d.signal.bound() / mode_mass_at(sc, d.from));
    T.ilambda = half_inverse(G.lambda);
  }
}

double LyapunovMonitor::v2() {
  const FailedForceFit& xi = fit();
  const SegmentTerms& T = terms_;
  if (!T.defined) return kNaN;
  const StepPoint& p = sim_.point();
  double v = 0.5 * p.e * p.e + 0.5 * p.z2 * p.z2;
  for (std::size_t i = 0; i < T.modes.size(); ++i) {
    const SegmentTerms::Mode& m = T.modes[i];
    const ModeEstimates h = sim_.mode_estimates(static_cast<int>(i));
    v += term(m.a - h.a, T.ia) + term(m.b - h.b, T.ib) + term(m.c - h.c, T.ic) + term(m.vartheta - h.vartheta, T.iv) +
         term(m.D - h.D, T.iD);
    v += term(m.rho - h.rho, T.irho, m.w_rho);
  }
  if (sim_.controller().failure_compensation) {
    v += term(T.rho_knu - sim_.rho_knu_estimate(), T.i_rho_knu, T.w_knu);
    for (std::size_t k = 0; k < xi.xi.size(); ++k)
      v += term(xi.xi[k] - sim_.xi_estimate(static_cast<int>(k)), T.ixi, T.w_xi);
  }
  for (std::size_t j = 0; j < T.lambda.size(); ++j)
    v += term(T.lambda[j] - sim_.lambda_estimate(static_cast<int>(j)), T.ilambda);
  return v;
}

void LyapunovMonitor::annotate(Sample& sample) {
  sample.v2 = v2();
  sample.xi_true = xi_true();
}

void LyapunovMonitor::annotate(LightSample& sample) { sample.c[LightSample::v2] = v2(); }

}  // namespace hstsim
