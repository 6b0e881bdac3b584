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

TEST_P(PaperCase, SignalsAndEstimatesStayBounded) {
  const fixtures::RunResult r = fixtures::run(fixtures::paper_case(GetParam()));
  for (const Sample& s : r.samples) {
    ASSERT_LT(std::abs(s.p.ev), 1.0) << s.p.t;
    ASSERT_LT(std::abs(s.p.F), 3e6) << s.p.t;  // 3 MN: case 5's printed drag needs 2.6 MN
    ASSERT_TRUE(std::isfinite(s.est.rho) && s.est.rho > 0) << s.p.t;
    ASSERT_LT(std::abs(s.est.a), 10.0) << s.p.t;
    for (double xi : s.xi) ASSERT_LT(std::abs(xi), 5e6) << s.p.t;
    if (std::isfinite(s.healthy_est)) {
      ASSERT_TRUE(s.healthy_est > 1 && s.healthy_est < 100) << s.p.t;
    }
  }
}

// After every transient (initial error, mode switches, failure onsets) the error decays: 60 s
// later it is below a tenth of the transient's peak, or below 1 mm where the peak was small and
// the slow residual tracking error dominates. Theorem 5 (case 5) promises only a bounded ball:
// there the error must stay within 15 mm.
TEST_P(PaperCase, ErrorConvergesAfterEachTransient) {
  const int k = GetParam();
  const fixtures::RunResult r = fixtures::run(fixtures::paper_case(k));
  const double starts[] = {0, 400, 600, 800, 1000, 1200, 1400};
  for (double t0 : starts) {
    double peak = 0.0, later = 0.0;
    for (const Sample& s : r.samples) {
      if (s.p.t >= t0 && s.p.t < t0 + 20) peak = std::max(peak, std::abs(s.p.e));
      if (s.p.t >= t0 + 60 && s.p.t < t0 + 80) later = std::max(later, std::abs(s.p.e));
    }
    if (k == 5) {
      EXPECT_LT(later, 0.015) << "after t = " << t0;
    } else {
      EXPECT_LT(later, std::max(0.1 * peak, 1e-3)) << "after t = " << t0 << " (peak " << peak << " m)";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Section8, PaperCase, ::testing::Values(1, 2, 3, 4, 5));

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

TEST(Baselines, PidRunsAndIsWorseThanAdaptive) {
  Scenario sc = fixtures::paper_case(2);
  sc.controller.kind = ControllerKind::pid;
  const fixtures::RunResult p = fixtures::run(sc);
  ASSERT_EQ(p.status.state, RunState::finished);
  EXPECT_LT(p.metrics.max_abs_e_after_100s, 10.0);  // bounded, if poor
  EXPECT_GT(p.metrics.max_abs_e_after_100s, 0.05);
}

}  // namespace
}  // namespace hstsim
