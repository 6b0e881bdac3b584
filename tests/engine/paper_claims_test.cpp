// What the paper claims for each of its five cases (bounded signals, tracking error converging
// after each transient, bounded estimates) and the bar of the engine issue, on the presets'
// C++ transcription; the baselines on the same scenarios for comparison.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "paper_cases.hpp"
#include "test_support.hpp"

namespace hstsim {
namespace {

class PaperCase : public ::testing::TestWithParam<int> {};

TEST_P(PaperCase, TracksWithinTheBar) {
  const fixtures::RunResult r = fixtures::run(fixtures::paper_case(GetParam()));
  ASSERT_EQ(r.status.state, RunState::finished) << r.status.reason;
  EXPECT_EQ(r.metrics.steps, 2000000u);
  EXPECT_LT(r.metrics.max_abs_e_after_100s, 0.05);
  EXPECT_LT(r.metrics.final_abs_e, 0.005);
  RecordProperty("max_abs_e_after_100s_mm", std::to_string(r.metrics.max_abs_e_after_100s * 1e3));
}

// Every signal and every estimate of the active mode, at every output time, bounded: the
// estimated resistance terms of (33) each within 10 m/s^2 at the profile's top speed of 80 m/s
// (case 5's printed Delta c alone is 6.4 m/s^2 there, and the estimates absorb it), rho within
// a factor 100 of its truth, the forces within 3 MN.
TEST_P(PaperCase, SignalsAndEstimatesStayBounded) {
  const Scenario sc = fixtures::paper_case(GetParam());
  const fixtures::RunResult r = fixtures::run(sc);
  ASSERT_EQ(r.status.state, RunState::finished);
  for (const Sample& s : r.samples) {
    ASSERT_LT(std::abs(s.p.e), 1.0) << s.p.t;
    ASSERT_LT(std::abs(s.p.ev), 1.0) << s.p.t;
    ASSERT_LT(std::abs(s.p.F), 3e6) << s.p.t;  // 3 MN: case 5's printed drag needs 2.6 MN
    ASSERT_LT(std::abs(s.p.nu0), 3e6) << s.p.t;
    ASSERT_TRUE(std::isfinite(s.est.rho) && s.est.rho > 0 && s.est.rho < 100 * s.rho_true) << s.p.t;
    const double v_top = 80.0, limit = 10.0;  // m/s, m/s^2
    ASSERT_LT(std::abs(s.est.a), limit) << s.p.t;
    ASSERT_LT(std::abs(s.est.b) * v_top, limit) << s.p.t;
    ASSERT_LT(std::abs(s.est.c) * v_top * v_top, limit) << s.p.t;
    ASSERT_LT(std::abs(kGravity * s.est.vartheta), limit) << s.p.t;
    ASSERT_LT(std::abs(kCurvature * s.est.D), limit) << s.p.t;
    ASSERT_TRUE(std::isfinite(s.lambda) && s.lambda >= 0 && s.lambda < 100 * 700 / sc.train.mass) << s.p.t;
    for (double xi : s.xi) ASSERT_LT(std::abs(xi), 5e6) << s.p.t;
    if (std::isfinite(s.healthy_est)) {
      ASSERT_TRUE(s.healthy_est > 1 && s.healthy_est < 100) << s.p.t;
    }
    ASSERT_TRUE(std::isfinite(s.v2)) << s.p.t;
  }
}

INSTANTIATE_TEST_SUITE_P(Section8, PaperCase, ::testing::Values(1, 2, 3, 4, 5));

/// The error's peak in the 20 s after each transient (initial error, mode switches, failure
/// onsets) and its largest value 60 to 80 s after it.
struct Transient {
  double t0, peak, later;
};
std::vector<Transient> transients(const fixtures::RunResult& r) {
  std::vector<Transient> out;
  for (double t0 : {0.0, 400.0, 600.0, 800.0, 1000.0, 1200.0, 1400.0}) {
    Transient tr{t0, 0.0, 0.0};
    for (const Sample& s : r.samples) {
      if (s.p.t >= t0 && s.p.t < t0 + 20) tr.peak = std::max(tr.peak, std::abs(s.p.e));
      if (s.p.t >= t0 + 60 && s.p.t < t0 + 80) tr.later = std::max(tr.later, std::abs(s.p.e));
    }
    out.push_back(tr);
  }
  return out;
}

class ConvergingCase : public ::testing::TestWithParam<int> {};

// Theorems 1-4: after every transient the error decays, 60 s later below a tenth of the
// transient's peak, or below 1 mm where the peak was small and the slow residual tracking error
// dominates.
TEST_P(ConvergingCase, ErrorConvergesAfterEachTransient) {
  for (const Transient& tr : transients(fixtures::run(fixtures::paper_case(GetParam()))))
    EXPECT_LT(tr.later, std::max(0.1 * tr.peak, 1e-3)) << "after t = " << tr.t0 << " (peak " << tr.peak << " m)";
}

INSTANTIATE_TEST_SUITE_P(Theorems1To4, ConvergingCase, ::testing::Values(1, 2, 3, 4));

// Theorem 5 promises a bounded ball, not convergence: after every transient of case 5 the error
// is back within 15 mm.
TEST(Theorem5, ErrorReturnsToABallAfterEachTransient) {
  for (const Transient& tr : transients(fixtures::run(fixtures::paper_case(5))))
    EXPECT_LT(tr.later, 0.015) << "after t = " << tr.t0 << " (peak " << tr.peak << " m)";
}

// The fixed-gain backstepping law (initial estimates, no adaptation) cannot cancel a stuck motor:
// on the failure cases its error while the motor is stuck is several times the adaptive one.
TEST(Baselines, FixedGainIsVisiblyWorseOnFailureCases) {
  for (int k : {2, 3, 4}) {
    Scenario adaptive = fixtures::paper_case(k);
    Scenario fixed = adaptive;
    fixed.controller.kind = ControllerKind::fixed_gain;
    const fixtures::RunResult a = fixtures::run(adaptive);
    const fixtures::RunResult f = fixtures::run(fixed);
    ASSERT_EQ(f.status.state, RunState::finished);
    EXPECT_GT(f.metrics.max_abs_e_after_100s, 3.0 * a.metrics.max_abs_e_after_100s) << "case " << k;
    EXPECT_GT(f.metrics.rms_e, 3.0 * a.metrics.rms_e) << "case " << k;
  }
}

// The PID baseline stays bounded on the failure case but tracks far worse than the adaptive law
// on the same scenario.
TEST(Baselines, PidStaysBoundedAndIsWorseThanAdaptive) {
  const Scenario adaptive = fixtures::paper_case(2);
  Scenario pid = adaptive;
  pid.controller.kind = ControllerKind::pid;
  const fixtures::RunResult a = fixtures::run(adaptive);
  const fixtures::RunResult p = fixtures::run(pid);
  ASSERT_EQ(a.status.state, RunState::finished);
  ASSERT_EQ(p.status.state, RunState::finished);
  EXPECT_LT(p.metrics.max_abs_e_after_100s, 10.0);  // bounded, if poor
  EXPECT_GT(p.metrics.max_abs_e_after_100s, 5.0 * a.metrics.max_abs_e_after_100s);
  EXPECT_GT(p.metrics.final_abs_e, 5.0 * a.metrics.final_abs_e);
}

}  // namespace
}  // namespace hstsim
