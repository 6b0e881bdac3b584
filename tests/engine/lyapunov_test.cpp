// The adaptive laws against the Lyapunov function V2 of (40)/(53), computed with the true
// parameters: the corrected laws make it non-increasing between switching instants, and exactly
// V2' = -r1 z1^2 - r2 z2^2 (- (k1 x2^2 + k2 x2^4) z2^2 with nonlinear damping) when no
// discontinuous robust term acts. The printed signs break both.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/core/lyapunov_monitor.hpp"
#include "paper_cases.hpp"
#include "test_support.hpp"

namespace hstsim {
namespace {

using fixtures::paper_switches;
using fixtures::spans_switch;

/// The largest acceleration the sgn terms can switch by: m k_nu (lambda / rho0 + delta0 / rho0_knu).
double switching_acceleration(const Scenario& sc) {
  const DesignBounds b = design_bounds(sc);
  double lambda = 0.0;
  for (const DisturbanceSpec& d : sc.disturbance) lambda = std::max(lambda, d.bound.value_or(d.signal.bound()));
  lambda /= sc.train.mass;
  const double k = sc.train.motors;
  const double per_motor = lambda / b.rho0 + (sc.controller.failure_compensation ? b.delta0 / b.rho0_knu : 0.0);
  return k * per_motor / sc.train.mass * (sc.controller.failure_compensation ? 1.0 : 1.0 / k);
}

class V2NonIncreasing : public ::testing::TestWithParam<int> {};

// Theorems 1-4 promise V2' <= -r1 z1^2 - r2 z2^2 <= 0 between switching instants. RK4 with a
// discontinuous sgn term chatters z2 by about a_sw dt per step, so V2 may rise by that squared
// per step: the stated tolerance is (steps per interval) (a_sw dt)^2 + 1e-10 V2.
TEST_P(V2NonIncreasing, BetweenSwitchingInstants) {
  const Scenario sc = fixtures::paper_case(GetParam());
  const double a_sw = switching_acceleration(sc);
  const double steps = sc.output_every / sc.dt;
  const double jitter = steps * (a_sw * sc.dt) * (a_sw * sc.dt);
  const fixtures::RunResult r = fixtures::run(sc);
  ASSERT_EQ(r.status.state, RunState::finished);
  int intervals = 0;
  double worst = 0.0;
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const Sample& a = r.samples[i - 1];
    const Sample& b = r.samples[i];
    ASSERT_TRUE(std::isfinite(b.v2)) << "t = " << b.p.t;
    if (spans_switch(a.p.t, b.p.t, paper_switches())) continue;
    ++intervals;
    const double rise = b.v2 - a.v2;
    worst = std::max(worst, rise);
    ASSERT_LE(rise, jitter + 1e-10 * b.v2) << "V2 rose between t = " << a.p.t << " and " << b.p.t;
  }
  EXPECT_GT(intervals, 19000);
  RecordProperty("worst_rise", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(PaperCases1To4, V2NonIncreasing, ::testing::Values(1, 2, 3, 4));

// The rise seen in case 3 is integration error of the sgn term, not a flaw of the law: it
// shrinks with the step.
TEST(V2NonIncreasing, ChatteringRiseShrinksWithTheStep) {
  auto worst_rise = [](double dt) {
    Scenario sc = fixtures::paper_case(3);
    sc.dt = dt;
    sc.duration = 700;
    const fixtures::RunResult r = fixtures::run(sc);
    double worst = 0.0;
    for (std::size_t i = 1; i < r.samples.size(); ++i)
      if (r.samples[i].p.t > 600.5) worst = std::max(worst, r.samples[i].v2 - r.samples[i - 1].v2);
    return worst;
  };
  const double coarse = worst_rise(1e-3);
  const double fine = worst_rise(2.5e-4);
  EXPECT_GT(coarse, 0.0);
  EXPECT_LT(fine, coarse / 3.0);
}

/// A paper scenario with no disturbance and no robust sgn terms, so V2 is smooth.
Scenario smooth_case(int k) {
  Scenario sc = fixtures::paper_case(k);
  sc.disturbance.clear();
  sc.uncertainty = {};
  sc.duration = 1300;
  return sc;
}

/// Compares V2(b) - V2(a) with the integral of the predicted V2' over every output interval
/// that spans no switching instant; returns the worst mismatch relative to the interval's
/// integral, with a floor of 1e-10 V2(0) far above the rounding noise of V2 (~1e-15) and far
/// below its changes in a transient.
double worst_identity_mismatch(const Scenario& sc) {
  const ControllerSpec& c = sc.controller;
  auto predicted = [&](const StepPoint& p) {
    double d = -c.r1 * p.e * p.e - c.r2 * p.z2 * p.z2;
    if (c.nonlinear_damping) d -= (c.k1 * p.v * p.v + c.k2 * p.v * p.v * p.v * p.v) * p.z2 * p.z2;
    return d;
  };
  double interval = 0.0;  // trapezoid over the steps since the last output
  double prev_rate = 0.0;
  std::vector<double> per_output;  // the integral over the interval ending at each output
  fixtures::RunResult r = fixtures::run(sc, [&](const Simulation& sim) {
    const double rate = predicted(sim.point());
    interval += 0.5 * (rate + prev_rate) * sim.last_step();
    prev_rate = rate;
    if (sim.at_output()) {
      per_output.push_back(interval);
      interval = 0.0;
    }
  });
  EXPECT_EQ(r.status.state, RunState::finished);
  const double floor = 1e-10 * r.samples.front().v2;
  double worst = 0.0;
  for (std::size_t i = 2; i < r.samples.size(); ++i) {
    const Sample& a = r.samples[i - 1];
    const Sample& b = r.samples[i];
    if (spans_switch(a.p.t, b.p.t, paper_switches())) continue;
    const double dv = b.v2 - a.v2;
    const double di = per_output[i - 1];
    worst = std::max(worst, std::abs(dv - di) / (std::abs(di) + floor));
  }
  return worst;
}

// Trapezoid over 1 ms steps of a signal varying on seconds: relative error ~1e-6; a wrong sign
// or weight in any adaptive law shows as an O(1) mismatch.
TEST(V2Identity, HealthyLawTheorem1) { EXPECT_LT(worst_identity_mismatch(smooth_case(1)), 1e-3); }
TEST(V2Identity, FailureCompensationTheorem2) { EXPECT_LT(worst_identity_mismatch(smooth_case(2)), 1e-3); }
TEST(V2Identity, NonlinearDampingTheorem5WithoutUncertainty) {
  EXPECT_LT(worst_identity_mismatch(smooth_case(5)), 1e-3);
}
TEST(V2Identity, PrintedSignsBreakIt) {
  Scenario sc = smooth_case(2);
  sc.controller.paper_signs = true;  // (44) with a minus
  EXPECT_GT(worst_identity_mismatch(sc), 0.1);
  Scenario damped = smooth_case(5);
  damped.duration = 200;
  damped.controller.paper_signs = true;  // (61) with -nu_Delta
  EXPECT_GT(worst_identity_mismatch(damped), 0.1);
}

// The paper-literal (54), lambda' = -Gamma z2 sgn(z2) = -Gamma |z2|, can only decrease: the
// estimate of the last piece, whose true bound is 0, runs negative at once. The corrected law
// only increases the estimates.
TEST(BoundEstimate, PrintedLaw54RunsNegative) {
  Scenario sc = fixtures::paper_case(4);
  sc.duration = 1300;
  Scenario literal = sc;
  literal.controller.paper_signs = true;
  const fixtures::RunResult ok = fixtures::run(sc);
  const fixtures::RunResult bad = fixtures::run(literal);
  double lowest_ok = 1.0, lowest_bad = 1.0;
  double prev_bad = ok.samples.front().lambda;
  for (std::size_t i = 0; i < ok.samples.size(); ++i) {
    lowest_ok = std::min(lowest_ok, ok.samples[i].lambda);
    lowest_bad = std::min(lowest_bad, bad.samples[i].lambda);
    if (ok.samples[i].p.t < 399.9) {  // one piece: the printed law never raises its estimate
      EXPECT_LE(bad.samples[i].lambda, prev_bad);
      prev_bad = bad.samples[i].lambda;
    }
  }
  EXPECT_GE(lowest_ok, 0.0);
  EXPECT_LT(lowest_bad, 0.0) << "printed (54) should drive the estimate below zero";
}

TEST(Lyapunov, UndefinedForBaselines) {
  for (ControllerKind kind : {ControllerKind::fixed_gain, ControllerKind::pid}) {
    Scenario sc = fixtures::paper_case(2);
    sc.duration = 1;
    sc.controller.kind = kind;
    Simulation sim(sc);
    LyapunovMonitor monitor(sim);
    EXPECT_TRUE(std::isnan(monitor.v2()));
    sim.step();
    EXPECT_TRUE(std::isnan(monitor.v2()));
  }
}

// V2(0) of case 2 written out by hand from (40) with the weights of engine/MODEL.md: every
// estimate starts at 80 % of its truth, the train is healthy (g = k_nu = 16, true xi = 0), and
// z1 = z2 = x1(0) = -0.55 m (the reference starts at rest).
TEST(Lyapunov, StartsAtTheValueOfItsInitialErrors) {
  const Scenario sc = fixtures::paper_case(2);
  Simulation sim(sc);
  LyapunovMonitor monitor(sim);
  const ControllerSpec c = effective_controller(sc);
  const AdaptationGains& G = c.gains;
  const double M = sc.train.mass, g = 16.0, m = 1.0 / M, err = 0.2;
  double v = 0.5 * 0.55 * 0.55 + 0.5 * 0.55 * 0.55;
  for (const ModeSpec& mode : sc.modes) {
    const double vartheta = std::sin(mode.theta_deg * M_PI / 180.0);
    v += 0.5 * (std::pow(err * mode.a, 2) / G.a + std::pow(err * mode.b, 2) / G.b + std::pow(err * mode.c, 2) / G.c +
                std::pow(err * vartheta, 2) / G.theta + std::pow(err * mode.D, 2) / G.D);
    v += m * g / (2 * *G.rho) * std::pow(err / (m * g), 2);  // rho_i = 1 / (m g)
  }
  v += m * g / (2 * *G.rho_knu) * std::pow(err / g, 2);  // rho_knu = 1 / g
  EXPECT_NEAR(monitor.v2(), v, 1e-12 * v);
  EXPECT_NEAR(v, 0.4106, 5e-4);  // dominated by the z terms (0.3025) and the rho_knu term
}

}  // namespace
}  // namespace hstsim
