#pragma once
// Classical fixed-step Runge-Kutta 4. Knows nothing about trains: it advances y' = f(t, y)
// given f and the first stage k1 = f(t, y), which the caller keeps from the previous step's
// end (it is also what the caller reports as the outputs at t).

namespace hstsim {

/// Scratch space for one step, kept by the caller so that stepping never allocates.
template <class Vec>
struct Rk4Scratch {
  Vec k2, k3, k4, tmp;
};

/// y(t_end) = y + h/6 (k1 + 2 k2 + 2 k3 + k4), h = t_end - t, on the first n entries of the
/// vectors (contiguous, with data()); f(t, y, dy) writes dy = f(t, y) on those entries.
/// Stages 2 and 3 share the time t + h/2 and stage 4 is evaluated at exactly t_end (not t + h,
/// which may differ by an ulp), so that f can evaluate time signals once per distinct time.
/// N >= 0: n is the constant N, so that the loops unroll (the same operations per entry).
template <int N = -1, class Vec, class F>
void rk4_step(F&& f, double t, double t_end, Vec& y, const Vec& k1, Rk4Scratch<Vec>& s, int n) {
  if constexpr (N >= 0) n = N;
  const double h = t_end - t;
  const double half = 0.5 * h;
  const double t_half = t + half;
  double* yy = y.data();
  double* tmp = s.tmp.data();
  const double* a = k1.data();
  const double* b = s.k2.data();
  const double* c = s.k3.data();
  const double* d = s.k4.data();
  for (int i = 0; i < n; ++i) tmp[i] = yy[i] + half * a[i];
  f(t_half, s.tmp, s.k2);
  for (int i = 0; i < n; ++i) tmp[i] = yy[i] + half * b[i];
  f(t_half, s.tmp, s.k3);
  for (int i = 0; i < n; ++i) tmp[i] = yy[i] + h * c[i];
  f(t_end, s.tmp, s.k4);
  const double sixth = h / 6.0;
  for (int i = 0; i < n; ++i) yy[i] += sixth * (a[i] + 2.0 * (b[i] + c[i]) + d[i]);
}

}  // namespace hstsim
