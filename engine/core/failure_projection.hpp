#pragma once
// The true xi of (13)-(14): the failed motors' parametric force written on the controller's
// basis varpi = [1, f_1(t), ...]. Only the Lyapunov monitor needs it; the controller never does.

#include "engine/core/scenario.hpp"
#include "engine/core/segment.hpp"

namespace hstsim {

/// Sets segment.xi_true (n_xi coefficients, N) and segment.xi_representable: false when the failed
/// force is not in the span of the basis (then (13) does not hold and V2 is undefined). With
/// n_xi = 0 (Theorem 1) the force is representable only if there is none.
void project_failed_force(const Scenario& scenario, Segment& segment, double t, int n_xi);

}  // namespace hstsim
