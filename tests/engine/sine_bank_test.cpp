// The sine bank's rotation (engine/core/sine_bank.hpp): the values it rotates stay those of the
// exact sinusoids, and steps on the dt grid share one set of rotation constants however far into
// the run they are (t = k dt rounds differently from step to step; beyond t of about 8,000 s at
// dt = 1 ms the rounding outgrew the old 1e-9 dt tolerance and every step recomputed them).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/core/sine_bank.hpp"

namespace hstsim {
namespace {

constexpr double kDt = 1.0e-3;  // s
const std::vector<std::pair<double, double>> kSinusoids = {{2.0 * M_PI / 37.0, 0.3}, {0.7, 0.0}, {3.1, -1.2}};

struct Values {
  std::vector<double> s_half, c_half, s_end, c_end;
  explicit Values(int n) : s_half(n), c_half(n), s_end(n), c_end(n) {}
};

SineBank bank_at(double t0) {
  SineBank bank;
  bank.set_nominal_step(kDt);
  bank.begin(t0);
  for (const auto& [omega, phase] : kSinusoids) bank.add(omega, phase);
  return bank;
}

/// Steps k0 + 1 .. k0 + steps on the grid t = k dt, re-synchronised as the simulation does; the
/// largest difference from the exact values at every step's end and midpoint.
double run_on_grid(SineBank& bank, std::uint64_t k0, std::uint64_t steps) {
  const int n = bank.size();
  Values v(n), exact_half(n), exact_end(n);
  double worst = 0.0;
  for (std::uint64_t k = k0 + 1; k <= k0 + steps; ++k) {
    const double t0 = static_cast<double>(k - 1) * kDt, t1 = static_cast<double>(k) * kDt;
    bank.advance(t1, k % SineBank::kResyncSteps == 0, v.s_half.data(), v.c_half.data(), v.s_end.data(), v.c_end.data());
    bank.exact_at(t0 + 0.5 * (t1 - t0), exact_half.s_end.data(), exact_half.c_end.data());
    bank.exact_at(t1, exact_end.s_end.data(), exact_end.c_end.data());
    for (int i = 0; i < n; ++i)
      worst = std::max({worst, std::abs(v.s_half[i] - exact_half.s_end[i]), std::abs(v.c_half[i] - exact_half.c_end[i]),
                        std::abs(v.s_end[i] - exact_end.s_end[i]), std::abs(v.c_end[i] - exact_end.c_end[i])});
  }
  return worst;
}

TEST(SineBank, EarlyInARunGridStepsShareOneRotationAndStayExact) {
  SineBank bank = bank_at(0.0);
  const double worst = run_on_grid(bank, 0, 20000);
  EXPECT_EQ(bank.rotations_computed(), 1);
  EXPECT_LT(worst, 1e-13);
}

TEST(SineBank, LateInALongRunGridStepsStillShareOneRotation) {
  // t from 30,000 s: ulp(t) is 3.6e-12 s, h = t_k - t_{k-1} differs from dt by up to a few of
  // them, far more than 1e-9 dt = 1e-12 s.
  const std::uint64_t k0 = 30'000'000;
  SineBank bank = bank_at(static_cast<double>(k0) * kDt);
  const double worst = run_on_grid(bank, k0, 20000);
  EXPECT_EQ(bank.rotations_computed(), 1);
  // The exact reference itself is sin(omega t + phase) at the rounded t: it moves by omega
  // ulp(t), about 1e-11 here, from the sinusoid on the true grid that the rotation follows.
  EXPECT_LT(worst, 1e-10);
}

TEST(SineBank, AShortStepOffTheGridRotatesByItsOwnLength) {
  // A step cut short to land on a switching instant is not a grid step: rotating it by dt would
  // put every sinusoid 0.6 dt ahead.
  SineBank bank = bank_at(10.0);
  const int n = bank.size();
  Values v(n), exact(n);
  const double t1 = 10.0 + 0.4 * kDt;
  bank.advance(t1, false, v.s_half.data(), v.c_half.data(), v.s_end.data(), v.c_end.data());
  bank.exact_at(t1, exact.s_end.data(), exact.c_end.data());
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(v.s_end[i], exact.s_end[i], 1e-13) << i;
    EXPECT_NEAR(v.c_end[i], exact.c_end[i], 1e-13) << i;
  }
  EXPECT_EQ(bank.rotations_computed(), 1);
}

}  // namespace
}  // namespace hstsim
