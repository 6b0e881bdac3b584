#include "server/render/column_decimation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace hstsim::render {
namespace {

std::vector<double> ramp(std::size_t n, double dt) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * dt;
  return t;
}

TEST(ColumnDecimation, KeepsFirstMinMaxLastOfEveryColumn) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise;
  const std::vector<double> t = ramp(100'000, 0.01);  // 1000 s
  std::vector<double> v(t.size());
  for (double& x : v) x = noise(rng);
  const int columns = 250;  // 400 samples a column
  std::vector<std::size_t> kept;
  decimate_min_max(t, v, 0.0, 999.99, columns, kept);
  ASSERT_LE(kept.size(), 4u * columns);
  ASSERT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  // Per column, the extremes of the data are among the kept samples.
  for (int c = 0; c < columns; ++c) {
    const std::size_t a = static_cast<std::size_t>(c) * 400, b = a + 400;
    const double mn = *std::min_element(v.begin() + a, v.begin() + b);
    const double mx = *std::max_element(v.begin() + a, v.begin() + b);
    bool has_min = false, has_max = false, has_first = false, has_last = false;
    for (std::size_t i : kept) {
      if (i < a || i >= b) continue;
      has_min |= v[i] == mn;
      has_max |= v[i] == mx;
      has_first |= i == a;
      has_last |= i == b - 1;
    }
    ASSERT_TRUE(has_min && has_max && has_first && has_last) << "column " << c;
  }
}

TEST(ColumnDecimation, ASingleSampleSpikeInTwoMillionSurvives) {
  const std::vector<double> t = ramp(2'000'001, 1e-3);
  std::vector<double> v(t.size(), 0.0);
  v[1'234'567] = 5.0;
  v[42] = -3.0;
  std::vector<std::size_t> kept;
  decimate_min_max(t, v, 0.0, 2000.0, 1200, kept);
  EXPECT_LE(kept.size(), 4u * 1200);
  EXPECT_NE(std::find(kept.begin(), kept.end(), 1'234'567u), kept.end());
  EXPECT_NE(std::find(kept.begin(), kept.end(), 42u), kept.end());
}

TEST(ColumnDecimation, FewSamplesAreKeptAsTheyAre) {
  const std::vector<double> t = {0, 1, 2, 3, 4};
  const std::vector<double> v = {0, 5, 1, 4, 2};
  std::vector<std::size_t> kept;
  decimate_min_max(t, v, 0.0, 4.0, 800, kept);
  EXPECT_EQ(kept, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(ColumnDecimation, WindowBringsOneNeighbourOnEachSide) {
  const std::vector<double> t = ramp(1001, 1.0);
  std::vector<double> v(t.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.1 * static_cast<double>(i));
  std::vector<std::size_t> kept;
  decimate_min_max(t, v, 100.5, 200.5, 50, kept);
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(kept.front(), 100u);  // the last sample before the window
  EXPECT_EQ(kept.back(), 201u);   // the first after it
}

TEST(ColumnDecimation, NonFiniteSamplesBreakTheCurve) {
  const std::vector<double> t = ramp(10'000, 1.0);
  std::vector<double> v(t.size(), 1.0);
  v[5000] = std::nan("");
  v[7000] = INFINITY;
  std::vector<std::size_t> kept;
  decimate_min_max(t, v, 0.0, 9999.0, 100, kept);
  EXPECT_EQ(std::count(kept.begin(), kept.end(), kBreak), 2);
  for (std::size_t i : kept)
    if (i != kBreak) {
      EXPECT_TRUE(std::isfinite(v[i])) << i;
    }
  // All NaN: nothing to draw.
  std::vector<double> nan(t.size(), std::nan(""));
  decimate_min_max(t, nan, 0.0, 9999.0, 100, kept);
  EXPECT_TRUE(kept.empty());
}

TEST(ColumnDecimation, FiniteRangeIgnoresNaNAndInfinityAndTheOutside) {
  const std::vector<double> t = ramp(1000, 1.0);
  std::vector<double> v(t.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i);
  v[500] = std::nan("");
  v[501] = -INFINITY;
  const ValueRange r = finite_range(t, v, 100.0, 899.0);
  EXPECT_DOUBLE_EQ(r.lo, 100.0);
  EXPECT_DOUBLE_EQ(r.hi, 899.0);
  EXPECT_TRUE(finite_range(t, v, 2000.0, 3000.0).empty());
}

}  // namespace
}  // namespace hstsim::render
