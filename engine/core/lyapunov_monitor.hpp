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
// m k_nu / Gamma on the rho terms are what the derivation of (45) needs (MODEL.md).
// Between switching instants the corrected laws give V2' <= -r1 z1^2 - r2 z2^2 (Theorems 1-4).

#include "engine/core/scenario.hpp"
#include "engine/core/segment.hpp"
#include "engine/core/simulation.hpp"

namespace hstsim {

struct LyapunovInputs {
  const Scenario& scenario;
  const Segment& segment;
  const Estimates& estimates;
  double z1;  // m
  double z2;  // m/s
  const double* vartheta = nullptr;  // sin(theta_i) per mode, precomputed (null: computed here)
};

/// V2, or NaN where it is undefined: baselines, a zero adaptation gain with a nonzero error,
/// or a failed force outside the basis span.
double lyapunov_v2(const LyapunovInputs& in);

}  // namespace hstsim
