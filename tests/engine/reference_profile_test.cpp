// The reference curve's closed form against numerical integration and differentiation of itself.

#include "engine/core/reference_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "paper_cases.hpp"

namespace hstsim {
namespace {

const ReferenceProfile& paper_profile() {
  static const ReferenceProfile p(fixtures::paper_case(1).reference);
  return p;
}

// Composite Simpson over [a, b] with n (even) panels.
template <class F>
double simpson(F&& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
  return s * h / 3.0;
}

TEST(ReferenceProfile, DistanceIsTheIntegralOfSpeed) {
  const ReferenceProfile& p = paper_profile();
  // Integrate piecewise between breakpoints, where the speed is smooth.
  std::vector<double> knots = {0.0};
  for (double t : p.breakpoints()) knots.push_back(t);
  double x = 0.0;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    x += simpson([&](double t) { return p.at(t).v; }, knots[i], knots[i + 1], 2000);
    // Absolute tolerance: Simpson on a raised cosine of 200-300 s with 2000 panels.
    EXPECT_NEAR(p.at(knots[i + 1]).x, x, 1e-6) << "at t = " << knots[i + 1];
  }
  // The paper profile covers 109 km and stops.
  EXPECT_NEAR(p.at(2000).x, 109000.0, 1e-6);
  EXPECT_EQ(p.at(2000).v, 0.0);
}

TEST(ReferenceProfile, AccelerationIsTheDerivativeOfSpeed) {
  const ReferenceProfile& p = paper_profile();
  const double h = 1e-4;
  for (double t = 0.5; t < 2000; t += 13.7) {
    const double dv = (p.at(t + h).v - p.at(t - h).v) / (2 * h);
    const double dx = (p.at(t + h).x - p.at(t - h).x) / (2 * h);
    EXPECT_NEAR(p.at(t).a, dv, 1e-7) << "t = " << t;
    EXPECT_NEAR(p.at(t).v, dx, 1e-5) << "t = " << t;
  }
}

TEST(ReferenceProfile, ContinuousAcrossTransitions) {
  const ReferenceProfile& p = paper_profile();
  for (double t : p.breakpoints()) {
    const ReferencePoint before = p.at(std::nextafter(t, 0.0));
    const ReferencePoint after = p.at(t);
    EXPECT_NEAR(before.x, after.x, 1e-9) << t;
    EXPECT_NEAR(before.v, after.v, 1e-12) << t;
    EXPECT_NEAR(before.a, after.a, 1e-12) << t;  // raised cosine: zero at both ends
  }
}

TEST(ReferenceProfile, CruiseSpeedsOfThePaperProfile) {
  const ReferenceProfile& p = paper_profile();
  EXPECT_DOUBLE_EQ(p.at(400).v, 50.0);
  EXPECT_DOUBLE_EQ(p.at(1000).v, 80.0);
  EXPECT_DOUBLE_EQ(p.at(1600).v, 50.0);
  EXPECT_DOUBLE_EQ(p.at(150).v, 25.0);  // half way through the raised cosine
  EXPECT_DOUBLE_EQ(p.at(0).x, 0.0);
}

TEST(ReferenceProfile, StartsCruisingWhenTheFirstTransitionIsLate) {
  ReferenceSpec spec{10.0, {{100, 200, 5, 15}}};
  ReferenceProfile p(spec);
  EXPECT_DOUBLE_EQ(p.at(0).x, 10.0);
  EXPECT_DOUBLE_EQ(p.at(50).x, 10.0 + 5 * 50);
  EXPECT_DOUBLE_EQ(p.at(50).v, 5.0);
  EXPECT_NEAR(p.at(300).x, 10.0 + 5 * 100 + 1000 + 15 * 100, 1e-9);
}

}  // namespace
}  // namespace hstsim
