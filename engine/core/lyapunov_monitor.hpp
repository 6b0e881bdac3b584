#pragma once
// The Lyapunov function V2 of (40) (Theorems 2-5), (25) (Theorem 1) and (53) (with the bound
// estimates of Theorem 4), evaluated with the true parameters, which the simulator knows:
//
//   V2 = z1^2/2 + z2^2/2
//      + sum_i [ a~_i^2/Ga + b~_i^2/Gb + c~_i^2/Gc + vartheta~_i^2/Gv + D~_i^2/GD ] / 2
//      + sum_i m_i g / (2 Gm) rho~_i^2                         rho_i = 1 / (m_i g)
//      + m g / (2 Gknu) rho_knu~^2 + m / (2 Gxi) |xi~|^2       rho_knu = 1 / g      (failure comp.)
//      + sum_j lambda~_j^2 / (2 Gl)                                                   (Theorem 4)
//
// with g = k_nu for the per-motor laws (Theorems 2-5) and g = k_nu / n for Theorem 1's total
// force law, m the active mode's 1/M, and x~ = x - x^ (truth minus estimate). The weights
// m k_nu / Gamma on the rho terms are what the derivation of (45) needs (engine/MODEL.md,
// "Sign corrections", "The weights"). Between switching instants the corrected laws give
// V2' <= -r1 z1^2 - r2 z2^2 (Theorems 1-4).
//
// An observer of a Simulation: the simulation never computes V2 (nor the true xi it needs);
// whoever wants it (the trace, the live history, the tests) keeps a monitor beside the run and
// asks. The dependency points one way: this header includes the simulation's, never back.

#include <cstdint>
#include <vector>

#include "engine/core/failure_projection.hpp"
#include "engine/core/simulation.hpp"

namespace hstsim {

class LyapunovMonitor {
 public:
  /// Watches `sim`, which must outlive the monitor.
  explicit LyapunovMonitor(const Simulation& sim);

  /// V2 at the simulation's current point, or NaN where it is undefined: baselines, a zero
  /// adaptation gain with a nonzero error, or a failed force outside the basis span.
  double v2();
  /// The failed force on the basis in the current segment, the "true xi" of (13); empty when the
  /// force is outside the basis span.
  const std::vector<double>& xi_true();

  /// Fills the observer's fields of a sample taken at the current point: v2 and xi_true.
  void annotate(Sample& sample);
  /// Fills the V2 channel of a light sample taken at the current point.
  void annotate(LightSample& sample);

 private:
  /// What V2 needs that only changes with the segment (every command rebuilds it, so gains
  /// changed live are seen): the true values and the 1/(2 Gamma) weights. The history asks for V2
  /// at 100 Hz of simulated time; recomputing these each time was most of V2's cost.
  struct SegmentTerms {
    bool defined = false;  // false: V2 is NaN in this segment (baseline, xi outside the span, g <= 0)
    double ia = 0, ib = 0, ic = 0, iv = 0, iD = 0, irho = 0;
    struct Mode {
      double a, b, c, vartheta, D, rho, w_rho;  // true values; rho = 1/(m_i g), weight m_i g
    };
    std::vector<Mode> modes;
    double rho_knu = 0, i_rho_knu = 0, w_knu = 0, ixi = 0, w_xi = 0;
    std::vector<double> lambda;  // true bound / M per disturbance (Theorem 4)
    double ilambda = 0;
  };

  /// The fit of the failed force and the segment's terms, once per segment (a 64-row
  /// least-squares fit).
  const FailedForceFit& fit();
  void rebuild_terms();

  const Simulation& sim_;
  std::vector<double> vartheta_;  // sin(theta_i) per mode
  std::uint64_t fit_serial_ = 0;  // segment the fit belongs to (0: none yet)
  FailedForceFit fit_;
  std::vector<double> xi_true_;
  SegmentTerms terms_;
};

}  // namespace hstsim
