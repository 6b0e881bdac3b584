#include "engine/core/failure_projection.hpp"

#include <Eigen/Dense>

namespace hstsim {

FailedForceFit fit_failed_force(const ControllerSpec& c, const Segment& s, double t) {
  const int n_xi = xi_size(c);
  FailedForceFit fit;
  fit.xi.assign(n_xi, 0.0);
  bool any_force = s.locked_force != 0.0;
  for (const ActiveFaultForce& ff : s.fault_forces) any_force |= ff.force != nullptr;
  if (!any_force) return fit;
  if (n_xi == 0) {
    fit.representable = false;
    return fit;
  }
  // Least squares over 64 instants spanning 1000 s: long against the basis periods of interest,
  // and an exact fit (to rounding) exactly when the force lies in the span.
  constexpr int kSamples = 64;
  constexpr double kSpan = 1000.0;
  Eigen::MatrixXd A(kSamples, n_xi);
  Eigen::VectorXd b(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const double tk = t + kSpan * k / (kSamples - 1);
    A(k, 0) = 1.0;
    for (int j = 1; j < n_xi; ++j) A(k, j) = c.basis[j - 1](tk, 0.0);
    double f = s.locked_force;
    for (const ActiveFaultForce& ff : s.fault_forces)
      if (ff.force) f += (*ff.force)(tk, ff.from);
    b[k] = f;
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  const double residual = (A * x - b).cwiseAbs().maxCoeff();
  const double scale = 1.0 + b.cwiseAbs().maxCoeff();
  fit.representable = residual <= 1e-7 * scale;
  if (fit.representable)
    for (int j = 0; j < n_xi; ++j) fit.xi[j] = x[j];
  return fit;
}

}  // namespace hstsim
