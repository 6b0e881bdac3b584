#pragma once
// Classical fixed-step Runge-Kutta 4. Knows nothing about trains: it advances y' = f(t, y)
// given f and the first stage k1 = f(t, y), which the caller keeps from the previous step's
// end (it is also what the caller reports as the outputs at t).

#include <Eigen/Core>

namespace hstsim {

/// The integrator's state type: a small vector on the stack (no allocation while stepping).
inline constexpr int kMaxStateSize = 40;
using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStateSize, 1>;

/// Scratch space for one step, kept by the caller so that stepping never allocates.
struct Rk4Scratch {
  StateVector k2, k3, k4, tmp;
};

/// y(t_end) = y + h/6 (k1 + 2 k2 + 2 k3 + k4), h = t_end - t; f(t, y, dy) writes dy = f(t, y).
/// Stages 2 and 3 share the time t + h/2 and stage 4 is evaluated at exactly t_end (not t + h,
/// which may differ by an ulp), so that f can evaluate time signals once per distinct time.
template <class F>
void rk4_step(F&& f, double t, double t_end, StateVector& y, const StateVector& k1, Rk4Scratch& s) {
  const double h = t_end - t;
  const double half = 0.5 * h;
  const double t_half = t + half;
  s.tmp.noalias() = y + half * k1;
  f(t_half, s.tmp, s.k2);
  s.tmp.noalias() = y + half * s.k2;
  f(t_half, s.tmp, s.k3);
  s.tmp.noalias() = y + h * s.k3;
  f(t_end, s.tmp, s.k4);
  y += (h / 6.0) * (k1 + 2.0 * (s.k2 + s.k3) + s.k4);
}

}  // namespace hstsim
