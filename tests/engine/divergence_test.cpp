// Divergence is a state the simulation reports, not garbage in the trace.

#include <gtest/gtest.h>

#include <cmath>

#include "paper_cases.hpp"
#include "test_support.hpp"

namespace hstsim {
namespace {

// engine/MODEL.md, "Preset settings": the paper's literal "gains = 2" for (27)-(31) make the c-loop ring near
// sqrt(2) x2^2 rad/s, past RK4's stability limit at dt = 1 ms; the run diverges near 220 s.
TEST(Divergence, LiteralGainsOfTwoDivergeNear220s) {
  Scenario sc = fixtures::paper_case(1);
  sc.duration = 400;
  AdaptationGains& g = sc.controller.gains;
  g.a = g.b = g.c = g.theta = g.D = 2.0;
  const fixtures::RunResult r = fixtures::run(sc);
  ASSERT_EQ(r.status.state, RunState::diverged);
  EXPECT_GT(r.status.t, 150.0);
  EXPECT_LT(r.status.t, 300.0);
  EXPECT_FALSE(r.status.reason.empty());
  for (const Sample& s : r.samples) ASSERT_TRUE(std::isfinite(s.p.x)) << "garbage in the trace at " << s.p.t;
}

TEST(Divergence, LiteralGainsWorkWithASmallerStep) {
  Scenario sc = fixtures::paper_case(1);
  sc.duration = 300;
  sc.dt = 2e-4;
  AdaptationGains& g = sc.controller.gains;
  g.a = g.b = g.c = g.theta = g.D = 2.0;
  EXPECT_EQ(fixtures::run(sc).status.state, RunState::finished);
}

TEST(Divergence, PaperSignsDivergeInCase5) {
  Scenario sc = fixtures::paper_case(5);
  sc.duration = 400;
  sc.controller.paper_signs = true;
  const fixtures::RunResult r = fixtures::run(sc);
  ASSERT_EQ(r.status.state, RunState::diverged);
  EXPECT_NEAR(r.status.t, 224.0, 30.0);
}

TEST(Divergence, RunawayBeyondTheLimitIsReported) {
  Scenario sc = fixtures::paper_case(1);
  sc.duration = 100;
  sc.limits.max_abs_e = 0.1;  // the initial error is 0.55 m
  Simulation sim(sc);
  EXPECT_EQ(sim.status().state, RunState::diverged);
  EXPECT_NE(sim.status().reason.find("max_abs_e"), std::string::npos);
  const std::uint64_t before = sim.steps();
  sim.step();
  EXPECT_EQ(sim.steps(), before) << "a diverged run does not step";
}

}  // namespace
}  // namespace hstsim
