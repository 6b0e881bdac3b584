// Traction and braking limits (engine/MODEL.md, "Traction and braking limits"): the effort
// curves against hand-computed values, every motor within its curve at every step of runs that
// saturate hard, the curve evaluated at each RK4 stage's speed (against the closed form of a
// power-limited run), and the windup of the plain adaptive law against the freeze remedy.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/core/effort_curve.hpp"
#include "engine/core/run_metrics.hpp"
#include "engine/core/simulation.hpp"
#include "paper_cases.hpp"
#include "test_support.hpp"

namespace hstsim {
namespace {

EffortCurve curve(double max_force, double power) {
  EffortCurve c;
  c.max_force = max_force;
  c.power = power;
  return c;
}

TEST(EffortCurve, ParametersGiveConstantForceThenConstantPower) {
  const EffortCurve c = curve(3.0e5, 5.0e6);  // base speed 5e6 / 3e5 = 16.67 m/s
  EXPECT_EQ(c.at(0.0), 3.0e5);
  EXPECT_EQ(c.at(10.0), 3.0e5);
  EXPECT_EQ(c.at(16.0), 3.0e5);
  EXPECT_DOUBLE_EQ(c.at(20.0), 2.5e5);   // 5e6 / 20
  EXPECT_DOUBLE_EQ(c.at(50.0), 1.0e5);   // 5e6 / 50
  EXPECT_DOUBLE_EQ(c.at(-50.0), 1.0e5);  // a speed's sign does not matter
  EXPECT_DOUBLE_EQ(c.at(100.0), 5.0e4);
  for (double v : {0.5, 12.0, 16.6, 16.7, 33.3, 77.7, 97.2})
    EXPECT_DOUBLE_EQ(c.at(v), std::min(3.0e5, 5.0e6 / v)) << "v = " << v;
  EXPECT_EQ(curve(2.0e4, kInf).at(80.0), 2.0e4);  // force only: constant
  EXPECT_FALSE(EffortCurve{}.limited());
  EXPECT_EQ(EffortCurve{}.at(50.0), kInf);
}

TEST(EffortCurve, TableInterpolatesLinearlyAndHoldsItsLastForce) {
  EffortCurve c;
  c.table = {{0, 3.0e5}, {20, 3.0e5}, {60, 1.0e5}, {100, 5.0e4}};
  EXPECT_EQ(c.at(0.0), 3.0e5);
  EXPECT_EQ(c.at(10.0), 3.0e5);
  EXPECT_DOUBLE_EQ(c.at(40.0), 2.0e5);   // halfway from 3e5 to 1e5
  EXPECT_DOUBLE_EQ(c.at(50.0), 1.5e5);
  EXPECT_EQ(c.at(60.0), 1.0e5);          // on a point
  EXPECT_DOUBLE_EQ(c.at(80.0), 7.5e4);
  EXPECT_DOUBLE_EQ(c.at(-80.0), 7.5e4);
  EXPECT_EQ(c.at(100.0), 5.0e4);
  EXPECT_EQ(c.at(150.0), 5.0e4);         // beyond the table: its last force
}

TEST(MotorEnvelope, ClipsTractionAndBrakingSeparatelyAndUnderTheConstantCap) {
  const MotorEnvelope e(curve(3.0e5, 5.0e6), curve(2.0e5, 8.0e6), kInf);
  EXPECT_DOUBLE_EQ(e.clamp(1e9, 50.0), 1.0e5);   // traction: 5e6 / 50
  EXPECT_DOUBLE_EQ(e.clamp(-1e9, 50.0), -1.6e5); // braking: 8e6 / 50
  EXPECT_EQ(e.clamp(-1e9, 10.0), -2.0e5);        // braking below its base speed of 40 m/s
  EXPECT_EQ(e.clamp(5.0e4, 50.0), 5.0e4);        // within the curve: unchanged
  EXPECT_EQ(e.saturation(1.1e5, 50.0), 1);
  EXPECT_EQ(e.saturation(-1.7e5, 50.0), -1);
  EXPECT_EQ(e.saturation(-1.5e5, 50.0), 0);
  const MotorEnvelope capped(curve(3.0e5, 5.0e6), EffortCurve{}, 1.5e5);  // max_motor_force too
  EXPECT_EQ(capped.clamp(1e9, 10.0), 1.5e5);
  EXPECT_DOUBLE_EQ(capped.clamp(1e9, 50.0), 1.0e5);
  EXPECT_EQ(capped.clamp(-1e9, 50.0), -1.5e5);
  EXPECT_FALSE(MotorEnvelope(EffortCurve{}, EffortCurve{}, kInf).limited());
}

/// Four motors, one dead from 100 s, weak curves and a reference that asks for 0.6 m/s^2 up and
/// 0.8 m/s^2 down: the law (Theorem 2) asks for more than the motors give, both ways, for long.
Scenario hard_saturation() {
  Scenario sc = fixtures::paper_case(2);
  sc.name = "hard-saturation";
  sc.duration = 420;
  sc.train.motors = 4;
  sc.train.traction = curve(6.0e4, 1.2e6);  // per motor: 60 kN up to 20 m/s, 1.2 MW above
  sc.train.braking = curve(5.0e4, 1.5e6);   // 50 kN up to 30 m/s, 1.5 MW above
  sc.reference.transitions = {{0, 150, 0, 45}, {250, 360, 45, 0}};
  sc.faults = {};
  FaultSpec dead;
  dead.motor = 1;
  dead.from = 100;
  sc.faults.push_back(dead);
  sc.controller.gains = {};  // scaled with this train
  return sc;
}

TEST(TractionLimits, EveryMotorStaysWithinItsCurveAtEveryStep) {
  const Scenario sc = hard_saturation();
  ASSERT_TRUE(validate(sc).empty());
  const MotorEnvelope env(sc.train.traction, sc.train.braking, sc.train.max_motor_force);
  double at_traction = 0, at_braking = 0, max_excess = 0;
  std::uint64_t checked = 0;
  const fixtures::RunResult r = fixtures::run(sc, [&](const Simulation& sim) {
    const Sample s = sim.sample();
    const double v = s.p.v;
    double total = 0;
    for (int j = 0; j < sc.train.motors; ++j) {
      const double f = s.motor_force[j];
      total += f;
      if (!sim.motor_commanded(j)) {
        ASSERT_EQ(f, 0.0) << "the dead motor";
        continue;
      }
      // Within the curve at this speed, and exactly on it when the command is beyond it.
      max_excess = std::max({max_excess, f - env.traction(v), -f - env.braking(v)});
      ASSERT_LE(f, env.traction(v)) << "t = " << s.p.t << ", motor " << j + 1;
      ASSERT_GE(f, -env.braking(v)) << "t = " << s.p.t << ", motor " << j + 1;
      if (s.p.saturated > 0) {
        ASSERT_EQ(f, env.traction(v));
      } else if (s.p.saturated < 0) {
        ASSERT_EQ(f, -env.braking(v));
      } else {
        ASSERT_EQ(f, s.p.nu0);
      }
    }
    // The force the plant integrated is the motors' sum.
    ASSERT_NEAR(s.p.F, total, 1e-9 * std::max(1.0, std::abs(total))) << "t = " << s.p.t;
    if (s.p.saturated > 0) at_traction += sim.last_step();
    if (s.p.saturated < 0) at_braking += sim.last_step();
    ++checked;
  });
  ASSERT_EQ(r.status.state, RunState::finished);
  EXPECT_EQ(checked, r.metrics.steps);
  EXPECT_LE(max_excess, 0.0);
  // It saturates hard, both ways, or the checks above mean little.
  EXPECT_GT(at_traction, 30.0);
  EXPECT_GT(at_braking, 10.0);
  // metrics: the total, and per motor (the dead one only before it died).
  EXPECT_NEAR(r.metrics.saturated_s, at_traction + at_braking, 1e-6);
  ASSERT_EQ(r.metrics.saturated_s_per_motor.size(), 4u);
  for (int j = 1; j < 4; ++j) EXPECT_DOUBLE_EQ(r.metrics.saturated_s_per_motor[j], r.metrics.saturated_s);
  EXPECT_LT(r.metrics.saturated_s_per_motor[0], r.metrics.saturated_s - 10.0);
}

// A train above its base speed with the command beyond the curve for the whole run and no
// resistance: M v' = +-n P / v, so v(t)^2 = v0^2 +- 2 n P t / M. RK4 matches this closed form to
// rounding only if every stage clips at its own speed; a cap taken at the step's start speed
// is Euler's rule for that force, off by O(dt) (about 1e-4 m/s here).
TEST(TractionLimits, TheCurveIsEvaluatedAtEveryStagesSpeed) {
  for (const int direction : {+1, -1}) {
    SCOPED_TRACE(direction > 0 ? "traction" : "braking");
    Scenario sc;
    sc.duration = 10;
    sc.modes = {ModeSpec{}};  // no resistance
    sc.train.traction = curve(1.0e4, 2.0e5);  // base speed 20 m/s
    sc.train.braking = curve(1.0e4, 2.0e5);
    sc.initial.v = 30;
    sc.reference = ReferenceSpec{};
    sc.reference.x0 = direction * 1.0e5;  // far ahead or far behind: saturated throughout
    sc.limits.max_abs_e = 1.0e6;
    sc.controller.kind = ControllerKind::fixed_gain;
    ASSERT_TRUE(validate(sc).empty());
    const double nPM = 16 * 2.0e5 / 4.0e5;  // m^2/s^3
    double worst = 0;
    fixtures::run(sc, [&](const Simulation& sim) {
      const StepPoint& p = sim.point();
      ASSERT_EQ(p.saturated, direction) << "t = " << p.t;
      const double exact = std::sqrt(30.0 * 30.0 + direction * 2.0 * nPM * p.t);
      worst = std::max(worst, std::abs(p.v - exact));
    });
    EXPECT_LT(worst, 1e-10);
  }
}

/// Paper case 2's law, modes, disturbance and reference on a power-limited train: per motor 30 kN
/// up to 16.7 m/s and 500 kW above in traction (8 MW in all), 30 kN and 600 kW in braking; motor 1
/// dies at 1000 s (a dead motor is within any curve). The 50 -> 80 m/s ramp on [500, 700] asks for
/// 0.3 m/s^2 where the curve gives about 0.2: the train falls behind from about 590 s.
Scenario windup_case(AntiWindupKind remedy) {
  Scenario sc = fixtures::paper_case(2);
  sc.name = "windup";
  sc.train.traction = curve(3.0e4, 5.0e5);
  sc.train.braking = curve(3.0e4, 6.0e5);
  FaultSpec dead;
  dead.motor = 1;
  dead.from = 1000;
  sc.faults = {dead};
  sc.controller.anti_windup = remedy;
  return sc;
}

struct WindupResult {
  double max_ah = 0, max_rho = 0, min_rho = kInf, max_abs_e = 0, max_abs_e_after_900 = 0, final_abs_e = 0;
  double saturated_s = 0, end = 0;
  RunState state = RunState::running;
};

WindupResult run_windup(AntiWindupKind remedy) {
  const Scenario sc = windup_case(remedy);
  WindupResult w;
  const fixtures::RunResult r = fixtures::run(sc, [&](const Simulation& sim) {
    const ModeEstimates e = sim.mode_estimates(sim.segment().mode);  // the active mode's
    w.max_ah = std::max(w.max_ah, std::abs(e.a));
    w.max_rho = std::max(w.max_rho, e.rho);
    w.min_rho = std::min(w.min_rho, e.rho);
    if (sim.time() >= 900) w.max_abs_e_after_900 = std::max(w.max_abs_e_after_900, std::abs(sim.point().e));
    w.end = sim.time();
  });
  w.state = r.status.state;
  w.max_abs_e = r.metrics.max_abs_e;
  w.final_abs_e = r.metrics.final_abs_e;
  w.saturated_s = r.metrics.saturated_s;
  return w;
}

// The numbers of engine/MODEL.md, "Traction and braking limits". The true rho is M / k_nu =
// 2.5e4 kg (16 motors), 2.67e4 kg after the failure; the true a is 8.63e-3 m/s^2.
TEST(AntiWindup, FreezeKeepsTheEstimatesBoundedWhereThePlainLawWindsUp) {
  const WindupResult plain = run_windup(AntiWindupKind::none);
  const WindupResult freeze = run_windup(AntiWindupKind::freeze);
  for (const auto& [name, w] : {std::pair{"none", plain}, std::pair{"freeze", freeze}})
    std::printf("anti_windup %-6s: %s at %.1f s, max |ah| %.4g m/s^2, rho_h in [%.4g, %.4g] kg, max |e| %.4g m, "
                "max |e| after 900 s %.4g m, final |e| %.4g m, saturated %.1f s\n",
                name, w.state == RunState::finished ? "finished" : "diverged", w.end, w.max_ah, w.min_rho, w.max_rho,
                w.max_abs_e, w.max_abs_e_after_900, w.final_abs_e, w.saturated_s);
  // Both saturate from the ramp on; the plain law winds up without bound and the run diverges.
  EXPECT_GT(plain.saturated_s, 500.0);
  EXPECT_EQ(plain.state, RunState::diverged);
  EXPECT_GT(plain.max_rho, 1.0e12);
  EXPECT_GT(plain.max_ah, 1.0e4);
  // The freeze: the same physics (the train cannot follow the ramp, so tens of metres behind),
  // then back on the reference, every estimate within a factor of its truth.
  EXPECT_GT(freeze.saturated_s, 100.0);
  EXPECT_LT(freeze.saturated_s, 400.0);
  EXPECT_EQ(freeze.state, RunState::finished);
  EXPECT_LT(freeze.max_rho, 2.5e4);
  EXPECT_GT(freeze.min_rho, 1.8e4);
  EXPECT_LT(freeze.max_ah, 0.05);
  EXPECT_LT(freeze.max_abs_e, 100.0);
  EXPECT_LT(freeze.max_abs_e_after_900, 0.005);
  EXPECT_LT(freeze.final_abs_e, 0.001);
}

}  // namespace
}  // namespace hstsim
