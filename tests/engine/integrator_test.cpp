// The fixed-step RK4 on the closed loop: fourth order on a smooth scenario, landing on every
// switching instant, bit-identical repeats, and commands replayed from a schedule.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>

#include "engine/core/rk4.hpp"
#include "paper_cases.hpp"
#include "test_support.hpp"

namespace hstsim {
namespace {

TEST(Rk4, FourthOrderOnALinearOscillator) {
  // y'' = -y: the exact solution is cos t.
  auto f = [](double, const Eigen::Vector2d& y, Eigen::Vector2d& dy) { dy << y[1], -y[0]; };
  auto error = [&](double h) {
    Eigen::Vector2d y(1.0, 0.0), k1;
    Rk4Scratch<Eigen::Vector2d> s;
    double t = 0.0;
    const int n = static_cast<int>(std::lround(10.0 / h));
    for (int i = 0; i < n; ++i) {
      f(t, y, k1);
      rk4_step(f, t, (i + 1) * h, y, k1, s, 2);
      t = (i + 1) * h;
    }
    return std::abs(y[0] - std::cos(10.0));
  };
  EXPECT_NEAR(error(0.02) / error(0.01), 16.0, 0.5);
}

/// A paper scenario without the discontinuous robust terms (no disturbance bounds, no sgn).
Scenario smooth(double dt) {
  Scenario sc = fixtures::paper_case(2);
  sc.disturbance = {{0, kInf, std::nullopt, Signal{{SignalTerm::sine(100, 0.03)}}}};
  sc.duration = 40;
  sc.dt = dt;
  sc.output_every = 8.0;
  return sc;
}

Eigen::Matrix<double, 5, 1> final_state(const Scenario& sc) {
  Simulation sim(sc);
  while (!sim.done()) sim.step();
  const Sample s = sim.sample();
  Eigen::Matrix<double, 5, 1> v;
  v << s.p.x, s.p.v, s.est.rho, s.est.a * 1e3, s.xi.empty() ? 0.0 : s.xi[0] * 1e-5;
  return v;
}

TEST(Rk4, FourthOrderConvergenceOnTheClosedLoop) {
  // The fast initial transient (0.55 m error, Gamma_xi = 8e6) needs dt well below 1/64 s to be
  // in RK4's asymptotic range.
  const auto ref = final_state(smooth(1.0 / 8192));
  const double e1 = (final_state(smooth(1.0 / 256)) - ref).norm();
  const double e2 = (final_state(smooth(1.0 / 512)) - ref).norm();
  const double e3 = (final_state(smooth(1.0 / 1024)) - ref).norm();
  RecordProperty("ratios", std::to_string(e1 / e2) + " " + std::to_string(e2 / e3));
  std::printf("RK4 error ratios when dt halves: %.2f %.2f (errors %.3e %.3e %.3e)\n", e1 / e2, e2 / e3, e1, e2, e3);
  EXPECT_NEAR(e1 / e2, 16.0, 1.5);
  EXPECT_NEAR(e2 / e3, 16.0, 1.5);
}

TEST(Simulation, LandsOnEverySwitchingInstant) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 1300;
  sc.dt = 0.0007;  // does not divide the switching times
  std::vector<double> landed;
  fixtures::run(sc, [&](const Simulation& sim) {
    for (double s : {400.0, 600.0, 800.0, 804.0, 1000.0, 1200.0})
      if (sim.time() == s) landed.push_back(s);
  });
  EXPECT_EQ(landed, (std::vector<double>{400, 600, 800, 804, 1000, 1200}));
}

TEST(Simulation, OutputGridIsExact) {
  Scenario sc = fixtures::paper_case(1);
  sc.duration = 3;
  sc.dt = 0.0007;
  const fixtures::RunResult r = fixtures::run(sc);
  ASSERT_EQ(r.samples.size(), 31u);
  for (std::size_t i = 0; i < r.samples.size(); ++i) EXPECT_NEAR(r.samples[i].p.t, 0.1 * i, 1e-12);
}

bool bit_identical(const Sample& a, const Sample& b) {
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  const double* pa = &a.p.t;
  const double* pb = &b.p.t;
  for (std::size_t i = 0; i < sizeof(StepPoint) / sizeof(double); ++i)
    if (!same(pa[i], pb[i])) return false;
  if (!same(a.v2, b.v2) || !same(a.est.rho, b.est.rho) || !same(a.lambda, b.lambda) || a.xi.size() != b.xi.size()) return false;
  for (std::size_t k = 0; k < a.xi.size(); ++k)
    if (!same(a.xi[k], b.xi[k])) return false;
  return a.motor_force.size() == b.motor_force.size() &&
         std::memcmp(a.motor_force.data(), b.motor_force.data(), a.motor_force.size() * sizeof(double)) == 0;
}

TEST(Simulation, SameScenarioTwiceIsBitIdentical) {
  const Scenario sc = fixtures::paper_case(3);
  const fixtures::RunResult a = fixtures::run(sc);
  const fixtures::RunResult b = fixtures::run(sc);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    ASSERT_TRUE(bit_identical(a.samples[i], b.samples[i])) << "t = " << a.samples[i].p.t;
}

// What a live session does besides stepping must not change the trajectory: reading samples,
// and commands that change nothing (each one rebuilds the segment), at arbitrary steps.
TEST(Simulation, ReadsAndNoOpCommandsChangeNothing) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 700;
  Simulation plain(sc), busy(sc);
  LightSample ls;
  std::uint64_t n = 0;
  while (!plain.done()) {
    plain.step();
    busy.step();
    ++n;
    if (n % 97 == 0) busy.sample();
    if (n % 13 == 0) busy.light_sample(ls);
    if (n % 777 == 0) {
      ASSERT_FALSE(busy.apply(GainUpdate{}));
    }
    ASSERT_TRUE(std::memcmp(&plain.point(), &busy.point(), sizeof(StepPoint)) == 0) << "t = " << plain.time();
  }
}

// A session's commands, applied live at step boundaries, and the same commands written as a
// schedule at the times they were applied, give the same trajectory bit for bit.
TEST(Simulation, LiveCommandsReplayFromASchedule) {
  Scenario base = fixtures::paper_case(2);
  base.duration = 900;
  base.faults.clear();
  FaultSpec stuck;
  stuck.motor = 5;
  stuck.kind = FaultSpec::Kind::force;
  stuck.force = constant_signal(1.5e5);
  GainUpdate gains;
  gains.r2 = 2.5;
  FaultSpec lock;
  lock.motor = 7;
  lock.kind = FaultSpec::Kind::lock_in_place;

  // Live: commands at arbitrary step counts, one fault scheduled ahead of time.
  std::vector<ScheduledCommand> log;
  Simulation live(base);
  LyapunovMonitor monitor(live);
  std::vector<Sample> live_samples{fixtures::observed(live, monitor)};
  std::uint64_t n = 0;
  while (!live.done()) {
    live.step();
    ++n;
    if (n == 123457) {  // t = 123.457
      stuck.from = live.time();
      ASSERT_FALSE(live.apply(InjectFault{stuck}));
      log.push_back({live.time(), InjectFault{stuck}});
    }
    if (n == 300001) {
      ASSERT_FALSE(live.apply(gains));
      log.push_back({live.time(), gains});
    }
    if (n == 400000) {
      lock.from = 650.0;  // in the future
      ASSERT_FALSE(live.apply(InjectFault{lock}));
      log.push_back({650.0, InjectFault{lock}});
    }
    if (n == 512345) {
      ASSERT_FALSE(live.apply(RepairFault{1}));
      log.push_back({live.time(), RepairFault{1}});
    }
    if (live.at_output()) live_samples.push_back(fixtures::observed(live, monitor));
  }
  Scenario replay = base;
  std::stable_sort(log.begin(), log.end(), [](const auto& a, const auto& b) { return a.at < b.at; });
  replay.schedule = log;
  // Ids in the order the live session assigned them.
  std::get<InjectFault>(replay.schedule[0].command).fault.id = 1;
  std::get<InjectFault>(replay.schedule[3].command).fault.id = 2;
  ASSERT_TRUE(validate(replay).empty());
  const fixtures::RunResult r = fixtures::run(replay);
  ASSERT_EQ(r.samples.size(), live_samples.size());
  for (std::size_t i = 0; i < r.samples.size(); ++i)
    ASSERT_TRUE(bit_identical(r.samples[i], live_samples[i])) << "t = " << r.samples[i].p.t;
  EXPECT_EQ(r.samples.back().healthy_true, 15);  // motor 7 locked; motor 5 repaired
}

}  // namespace
}  // namespace hstsim
