// The headless run of `hstsim run`, called directly: outputs exactly on the output grid, metrics
// over every step (not only the outputs), refused scheduled commands collected, divergence.

#include "engine/runtime/headless_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "paper_cases.hpp"

namespace hstsim::runtime {
namespace {

Scenario short_case2(double duration) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = duration;
  return sc;
}

TEST(HeadlessRun, VisitsTheInitialPointAndEveryOutputTime) {
  const Scenario sc = short_case2(2.0);
  std::vector<double> times;
  const HeadlessRun run = run_headless(sc, [&](const Simulation& sim) {
    EXPECT_TRUE(sim.at_output());
    times.push_back(sim.time());
  });
  ASSERT_EQ(times.size(), 21u);  // 0, 0.1, ..., 2.0
  for (std::size_t j = 0; j < times.size(); ++j) EXPECT_NEAR(times[j], 0.1 * j, 1e-12) << j;
  EXPECT_EQ(run.status.state, RunState::finished);
  EXPECT_EQ(run.end_time, 2.0);
  EXPECT_TRUE(run.refused.empty());
}

TEST(HeadlessRun, MetricsCoverEveryStepPoint) {
  const Scenario sc = short_case2(20.0);
  const HeadlessRun run = run_headless(sc, [](const Simulation&) {});
  // The same accumulation by hand over every step point, as the metrics promise.
  Simulation sim(sc);
  MetricsAccumulator by_hand;
  by_hand.add(sim.point(), 0.0);
  while (!sim.done()) {
    sim.step();
    by_hand.add(sim.point(), sim.last_step());
  }
  const RunMetrics m = by_hand.result();
  EXPECT_EQ(run.metrics.steps, 20000u);
  EXPECT_EQ(run.metrics.steps, m.steps);
  EXPECT_EQ(run.metrics.max_abs_e, m.max_abs_e);
  EXPECT_EQ(run.metrics.rms_e, m.rms_e);
  EXPECT_EQ(run.metrics.max_abs_F, m.max_abs_F);
  EXPECT_EQ(run.metrics.chattering_hz, m.chattering_hz);
  EXPECT_EQ(run.metrics.final_abs_e, m.final_abs_e);
  EXPECT_EQ(run.metrics.max_abs_e, 0.55);  // the initial offset
}

TEST(HeadlessRun, CollectsTheScheduledCommandsTheRunRefuses) {
  // Valid as a scenario, refused when its time comes: fault 1 has already ended at t = 3 s.
  Scenario sc = short_case2(10.0);
  sc.faults.clear();
  FaultSpec f;
  f.motor = 1;
  f.from = 1.0;
  f.to = 2.0;
  f.force = constant_signal(0.0);
  sc.faults.push_back(f);
  GainUpdate g;
  g.r2 = 2.5;
  sc.schedule = {{3.0, Command{RepairFault{1}}}, {4.0, Command{g}}};
  ASSERT_TRUE(validate(sc).empty());
  double r2_at_end = 0.0;
  const HeadlessRun run = run_headless(sc, [&](const Simulation& sim) { r2_at_end = sim.controller().r2; });
  ASSERT_EQ(run.refused.size(), 1u);
  EXPECT_EQ(run.refused[0].kind, "command_error");
  EXPECT_DOUBLE_EQ(run.refused[0].t, 3.0);
  EXPECT_NE(run.refused[0].text.find("already ended"), std::string::npos) << run.refused[0].text;
  EXPECT_EQ(r2_at_end, 2.5) << "the run goes on: the later command applies";
  EXPECT_EQ(run.status.state, RunState::finished);
}

TEST(HeadlessRun, StopsAtADivergenceWithItsTimeAndReason) {
  Scenario sc = short_case2(100.0);
  sc.limits.max_abs_e = 0.1;  // the initial offset is 0.55 m
  int outputs = 0;
  const HeadlessRun run = run_headless(sc, [&](const Simulation&) { ++outputs; });
  EXPECT_EQ(run.status.state, RunState::diverged);
  EXPECT_FALSE(run.status.reason.empty());
  EXPECT_EQ(run.end_time, run.status.t);
  EXPECT_LT(run.metrics.steps, 100000u);
  EXPECT_LE(outputs, 1);
}

TEST(HeadlessRun, AVisitorsExceptionEndsTheRun) {
  const Scenario sc = short_case2(10.0);
  int outputs = 0;
  EXPECT_THROW(run_headless(sc,
                            [&](const Simulation&) {
                              if (++outputs == 3) throw std::runtime_error("disk full");
                            }),
               std::runtime_error);
  EXPECT_EQ(outputs, 3);
}

}  // namespace
}  // namespace hstsim::runtime
