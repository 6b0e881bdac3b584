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
  }
  return fit_;
}

const std::vector<double>& LyapunovMonitor::xi_true() {
  fit();
  return xi_true_;
}

double LyapunovMonitor::v2() {
  const Scenario& sc = sim_.scenario();
  const ControllerSpec& c = sim_.controller();
  const Segment& s = sim_.segment();
  if (c.kind != ControllerKind::adaptive) return kNaN;
  const FailedForceFit& xi = fit();
  if (!xi.representable) return kNaN;
  const AdaptationGains& G = c.gains;
  const double g = s.command_gain(c, sc.train.motors);
  if (!(g > 0.0)) return kNaN;

  const StepPoint& p = sim_.point();
  const double ia = half_inverse(G.a), ib = half_inverse(G.b), ic = half_inverse(G.c), iv = half_inverse(G.theta),
               iD = half_inverse(G.D), irho = half_inverse(*G.rho);
  double v = 0.5 * p.e * p.e + 0.5 * p.z2 * p.z2;
  for (std::size_t i = 0; i < sc.modes.size(); ++i) {
    const ModeSpec& m = sc.modes[i];
    const ModeEstimates h = sim_.mode_estimates(static_cast<int>(i));
    const double mi = 1.0 / mode_mass(m, sc.train);
    v += term(m.a - h.a, ia) + term(m.b - h.b, ib) + term(m.c - h.c, ic) + term(vartheta_[i] - h.vartheta, iv) +
         term(m.D - h.D, iD);
    v += term(1.0 / (mi * g) - h.rho, irho, mi * g);
  }
  if (c.failure_compensation) {
    v += term(1.0 / g - sim_.rho_knu_estimate(), half_inverse(*G.rho_knu), s.m * g);
    const double ixi = half_inverse(*G.xi);
    for (std::size_t k = 0; k < xi.xi.size(); ++k) v += term(xi.xi[k] - sim_.xi_estimate(static_cast<int>(k)), ixi, s.m);
  }
  if (c.unknown_disturbance_bounds) {
    for (std::size_t j = 0; j < sc.disturbance.size(); ++j) {
      const DisturbanceSpec& d = sc.disturbance[j];
      const double lambda = d.signal.bound() / mode_mass_at(sc, d.from);
      v += term(lambda - sim_.lambda_estimate(static_cast<int>(j)), half_inverse(G.lambda));
    }
  }
  return v;
}

void LyapunovMonitor::annotate(Sample& sample) {
  sample.v2 = v2();
  sample.xi_true = xi_true();
}

void LyapunovMonitor::annotate(LightSample& sample) { sample.c[LightSample::v2] = v2(); }

}  // namespace hstsim
