// The actuator bank against (67) and against the meaning of each fault kind.

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/lyapunov_monitor.hpp"
#include "engine/core/simulation.hpp"
#include "paper_cases.hpp"

namespace hstsim {
namespace {

/// Steps until time >= t (landing exactly on the output grid).
void run_to(Simulation& sim, double t) {
  while (!sim.done() && sim.time() < t - 1e-9) sim.step();
}

TEST(FailureModel, OutputsMatchEquation67AtSampleTimes) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 1300;
  Simulation sim(sc);
  struct Expect { double t; double f1; double healthy; };
  const Expect cases[] = {
      {599.9, NAN, 16}, {600.0, 2e5, 15}, {777.7, 2e5, 15}, {999.9, 2e5, 15},
      {1000.0, 2e5 * (1 + std::sin(0.05 * 1000 - 30)), 15}, {1100.3, 2e5 * (1 + std::sin(0.05 * 1100.3 - 30)), 15},
      {1199.9, 2e5 * (1 + std::sin(0.05 * 1199.9 - 30)), 15}, {1200.0, 0.0, 15}, {1250.0, 0.0, 15},
  };
  for (const Expect& e : cases) {
    run_to(sim, e.t);
    const Sample s = sim.sample();
    SCOPED_TRACE("t = " + std::to_string(e.t));
    ASSERT_NEAR(s.p.t, e.t, 1e-9);
    EXPECT_EQ(s.healthy_true, e.healthy);
    if (std::isnan(e.f1)) {
      EXPECT_DOUBLE_EQ(s.motor_force[0], s.p.nu0);  // healthy: the command
    } else {
      EXPECT_NEAR(s.motor_force[0], e.f1, 1e-9 * 2e5);
    }
    double total = 0.0;
    for (int j = 0; j < 16; ++j) {
      if (j > 0) {
        EXPECT_DOUBLE_EQ(s.motor_force[j], s.p.nu0);
      }
      total += s.motor_force[j];
    }
    EXPECT_NEAR(s.p.F, total, 1e-9 * std::abs(total) + 1e-6);  // (12)
  }
}

TEST(FailureModel, TrueXiIsTheFailureOnTheBasis) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 1300;
  Simulation sim(sc);
  LyapunovMonitor monitor(sim);
  run_to(sim, 700);
  ASSERT_EQ(monitor.xi_true().size(), 2u);
  EXPECT_NEAR(monitor.xi_true()[0], 2e5, 1e-3);
  EXPECT_NEAR(monitor.xi_true()[1], 0.0, 1e-3);
  run_to(sim, 1100);
  EXPECT_NEAR(monitor.xi_true()[0], 2e5, 1e-3);
  EXPECT_NEAR(monitor.xi_true()[1], 2e5, 1e-3);
  run_to(sim, 1250);
  EXPECT_NEAR(monitor.xi_true()[0], 0.0, 1e-6);
}

TEST(FailureModel, UnparameterizableTermAddsToTheFailedForce) {
  Scenario sc = fixtures::paper_case(3);
  sc.duration = 900;
  Simulation sim(sc);
  run_to(sim, 650);
  const Sample s = sim.sample();
  EXPECT_NEAR(s.motor_force[0], 2e5 + 3e4 * std::sin(0.07 * 650), 1e-6);
}

TEST(FailureModel, LossOfEffectivenessDeliversAFractionOfTheCommand) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 200;
  FaultSpec f;
  f.motor = 3;
  f.from = 100;
  f.kind = FaultSpec::Kind::effectiveness;
  f.effectiveness = 0.25;
  sc.faults = {f};
  Simulation sim(sc);
  run_to(sim, 99.9);
  EXPECT_EQ(sim.sample().healthy_true, 16);
  run_to(sim, 150);
  const Sample s = sim.sample();
  EXPECT_DOUBLE_EQ(s.healthy_true, 15.25);
  EXPECT_DOUBLE_EQ(s.motor_force[2], 0.25 * s.p.nu0);
  EXPECT_DOUBLE_EQ(s.motor_force[0], s.p.nu0);
}

TEST(FailureModel, LockInPlaceHoldsWhatTheMotorDeliveredWhenItFailed) {
  Scenario healthy = fixtures::paper_case(2);
  healthy.duration = 700;
  healthy.faults.clear();
  Scenario locked = healthy;
  FaultSpec f;
  f.motor = 2;
  f.from = 650;
  f.kind = FaultSpec::Kind::lock_in_place;
  locked.faults = {f};

  Simulation a(healthy);
  run_to(a, 650);
  const double delivered = a.sample().p.nu0;  // identical trajectories up to 650 s

  Simulation b(locked);
  run_to(b, 650);
  EXPECT_DOUBLE_EQ(b.sample().motor_force[1], delivered);
  run_to(b, 690);
  const Sample s = b.sample();
  EXPECT_DOUBLE_EQ(s.motor_force[1], delivered);
  EXPECT_NE(s.p.nu0, delivered);
  EXPECT_EQ(s.healthy_true, 15);
}

// The law asks for more than a motor can give at the start of case 1 (0.55 m behind): every
// healthy motor then delivers exactly the limit, and F is their sum.
TEST(FailureModel, ActuatorLimitClampsHealthyMotors) {
  Scenario sc = fixtures::paper_case(1);
  sc.duration = 5;
  sc.train.max_motor_force = 1e4;
  Simulation sim(sc);
  run_to(sim, 0.1);
  const Sample s = sim.sample();
  ASSERT_GT(std::abs(s.p.nu0), 1e4) << "the command must exceed the limit for this test to mean anything";
  for (double f : s.motor_force) EXPECT_EQ(std::abs(f), 1e4);
  EXPECT_NEAR(s.p.F, 16 * std::copysign(1e4, s.p.nu0), 1e-6);
}

}  // namespace
}  // namespace hstsim
