#pragma once
// The true xi of (13)-(14): the failed motors' parametric force written on the controller's
// basis varpi = [1, f_1(t), ...]. The controller never needs it; the Lyapunov monitor does, and
// the initial estimates are a fraction of it.

#include <vector>

#include "engine/core/scenario.hpp"
#include "engine/core/segment.hpp"

namespace hstsim {

struct FailedForceFit {
  std::vector<double> xi;    // N, n_xi coefficients (zeros when not representable)
  bool representable = true; // false: the failed force is outside the basis span, (13) fails
};

/// The failed force of `segment` (its faults' forces and its locked forces) on the basis of
/// `controller`, fitted over 64 instants from t (s). With n_xi = xi_size(controller) = 0
/// (Theorem 1) it is representable only if there is none.
FailedForceFit fit_failed_force(const ControllerSpec& controller, const Segment& segment, double t);

}  // namespace hstsim
