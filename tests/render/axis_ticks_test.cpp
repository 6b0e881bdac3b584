#include "server/render/axis_ticks.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hstsim::render {
namespace {

bool is_125(double step) {
  const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
  return std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9;
}

TEST(AxisTicks, StepsAreOneTwoFiveTimesAPowerOfTen) {
  for (double range : {1e-7, 3e-4, 0.37, 1.0, 7.3, 2000.0, 1.3e5, 6.02e23})
    for (double target : {2.0, 5.0, 7.0, 11.0}) {
      const double step = nice_step(0.0, range, target);
      EXPECT_TRUE(is_125(step)) << range << " / " << target << " -> " << step;
      const double count = range / step;
      EXPECT_GT(count, target / 3.0) << range << " / " << target;
      EXPECT_LT(count, target * 2.5) << range << " / " << target;
    }
  EXPECT_DOUBLE_EQ(nice_step(0, 2000, 10), 200.0);
  EXPECT_DOUBLE_EQ(nice_step(0, 1, 4), 0.2);
  EXPECT_DOUBLE_EQ(nice_step(-0.6, 0.05, 6), 0.1);
}

TEST(AxisTicks, TicksAreMultiplesOfTheStepInsideTheRange) {
  const AxisTicks t = make_ticks(-0.57, 0.031, 0.1);
  ASSERT_EQ(t.values.size(), 6u);
  EXPECT_DOUBLE_EQ(t.values.front(), -0.5);
  EXPECT_NEAR(t.values.back(), 0.0, 1e-15);
  EXPECT_EQ(t.labels.front(), "−0.5");  // U+2212
  EXPECT_EQ(t.labels.back(), "0.0");    // never "−0.0"
  EXPECT_EQ(t.exponent, 0);
  const AxisTicks ends = make_ticks(0.0, 2000.0, 200.0);
  EXPECT_EQ(ends.values.size(), 11u);  // both ends count
  EXPECT_EQ(ends.labels[5], "1000");
}

TEST(AxisTicks, LargeAndSmallValuesGetAMultiplier) {
  const AxisTicks big = make_ticks(0, 6e5, 2e5);
  EXPECT_EQ(big.exponent, 5);
  EXPECT_EQ(big.multiplier, "×10⁵");
  EXPECT_EQ(big.labels[1], "2");
  const AxisTicks small = make_ticks(-0.004, 0.004, 0.002);
  EXPECT_EQ(small.exponent, -3);
  EXPECT_EQ(small.multiplier, "×10⁻³");
  EXPECT_EQ(small.labels.front(), "−4");
}

TEST(AxisTicks, RoundLimitsContainTheDataAtRoundValues) {
  double lo = 0.0, hi = 108.7;
  round_limits(lo, hi, 5);
  EXPECT_LT(lo, 0.0);
  EXPECT_GT(hi, 108.7);
  EXPECT_GT(lo, -10.0);  // a minor tick of headroom, not a major one
  EXPECT_LT(hi, 120.0);
  EXPECT_NEAR(lo / 5.0, std::round(lo / 5.0), 1e-9);  // step 20 -> minor 5
  // Flat and missing data still give a usable range.
  double a = 3.0, b = 3.0;
  round_limits(a, b, 5);
  EXPECT_LT(a, 3.0);
  EXPECT_GT(b, 3.0);
  double c = 0.0, d = 0.0;
  round_limits(c, d, 5);
  EXPECT_LT(c, 0.0);
  EXPECT_GT(d, 0.0);
  double e = std::nan(""), f = 1.0;
  round_limits(e, f, 5);
  EXPECT_LT(e, f);
}

}  // namespace
}  // namespace hstsim::render
