// Modes that start by position (ModeSpec::at_position, the regions Omega_i of (6) in x): the
// switch lands on the crossing located inside the step, time and position modes mix by the rule
// of engine/MODEL.md ("Modes"), a ramp by position is a function of x evaluated at every RK4
// stage, a position never reached starts nothing, a train that rolls back leaves the region.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/core/simulation.hpp"

namespace hstsim {
namespace {

constexpr int kTheta = static_cast<int>(RampedParam::theta);

/// x_m(t) written out from the formula of reference_profile.hpp's header, independently of
/// ReferenceProfile: cruise, and in a transition x0 + v0 s + dv T (tau^2 / 2 + (cos 2 pi tau - 1) / (4 pi^2)).
double xm_closed_form(const ReferenceSpec& ref, double t) {
  constexpr double pi = std::numbers::pi;
  double x = ref.x0, t_c = 0.0, v = ref.transitions.empty() ? 0.0 : ref.transitions.front().v0;
  for (const ReferenceTransition& tr : ref.transitions) {
    if (t <= tr.t0) return x + v * (t - t_c);
    x += v * (tr.t0 - t_c);
    const double T = tr.t1 - tr.t0, dv = tr.v1 - tr.v0;
    if (t <= tr.t1) {
      const double tau = (t - tr.t0) / T;
      return x + tr.v0 * (t - tr.t0) + dv * T * (0.5 * tau * tau + (std::cos(2 * pi * tau) - 1) / (4 * pi * pi));
    }
    x += tr.v0 * T + 0.5 * dv * T;
    t_c = tr.t1;
    v = tr.v1;
  }
  return x + v * (t - t_c);
}

/// The t in [a, b] with x_m(t) = p, by bisection (x_m increasing there).
double bisect(const ReferenceSpec& ref, double p, double a, double b) {
  for (int i = 0; i < 200 && b - a > 1e-14; ++i) {
    const double m = 0.5 * (a + b);
    (xm_closed_form(ref, m) < p ? a : b) = m;
  }
  return 0.5 * (a + b);
}

ModeSpec position_mode(double at, double c = 1.12e-6, double theta_deg = 0.0) {
  ModeSpec m = paper_mode();
  m.at_position = at;
  m.c = c;
  m.theta_deg = theta_deg;
  return m;
}

ModeSpec time_mode(double from, double c) {
  ModeSpec m = paper_mode();
  m.from = from;
  m.c = c;
  return m;
}

/// Theorem 1 on a healthy train without disturbances, starting on the reference (0 -> 40 m/s
/// over a minute, then cruise) with every estimate exact: z1 = z2 = 0 stays so, x(t) = x_m(t)
/// to the integrator's error.
Scenario on_reference() {
  Scenario sc;
  sc.duration = 120;
  sc.output_every = 1.0;
  sc.reference = {0.0, {{0, 60, 0, 40}}};
  sc.initial = {0.0, 0.0, 1.0};
  sc.modes = {paper_mode(), position_mode(600.123456789, 9.12e-6), position_mode(2345.678901, 1.12e-6, 0.3)};
  return sc;
}

/// The rule of engine/MODEL.md, written out: the last mode whose start holds at (t, x).
int expected_mode(const Scenario& sc, double t, double x) {
  int a = 0;
  for (std::size_t i = 0; i < sc.modes.size(); ++i) {
    const ModeSpec& m = sc.modes[i];
    if (m.at_position ? *m.at_position <= x : m.from <= t) a = static_cast<int>(i);
  }
  return a;
}

struct ModeSwitch {
  int mode;
  double t, x, x_before;  // s, m: at the switch, and at the end of the step before
  bool on_grid;
  std::string text;
};

/// Runs sc to the end, checking after every step that the active mode follows the rule; returns
/// the mode events with the positions around them.
std::vector<ModeSwitch> run_checking_modes(const Scenario& sc) {
  Simulation sim(sc);
  std::vector<ModeSwitch> out;
  double x_before = sim.point().x;
  while (!sim.done()) {
    sim.step();
    EXPECT_EQ(sim.segment().mode, expected_mode(sc, sim.time(), sim.point().x)) << "t = " << sim.time();
    for (const SimEvent& e : sim.take_events())
      if (e.kind == SimEvent::Kind::mode) out.push_back({e.id, e.t, sim.point().x, x_before, sim.at_grid(), e.text});
    x_before = sim.point().x;
  }
  EXPECT_EQ(sim.status().state, RunState::finished);
  return out;
}

TEST(PositionMode, SwitchLandsOnTheExactCrossing) {
  const Scenario sc = on_reference();
  Simulation sim(sc);
  std::vector<double> switch_t;
  double x_before = sim.point().x;
  while (!sim.done()) {
    sim.step();
    const double tracking = std::abs(sim.point().e);
    ASSERT_LT(tracking, 1e-9) << "not on the reference at t = " << sim.time();
    for (const SimEvent& e : sim.take_events()) {
      if (e.kind != SimEvent::Kind::mode) continue;
      const double p = *sc.modes[e.id].at_position;
      // The step ends on the crossing, on the far side, the one before it short of it.
      EXPECT_EQ(e.t, sim.time());
      EXPECT_GE(sim.point().x, p);
      EXPECT_LT(x_before, p);
      EXPECT_FALSE(sim.at_grid());
      const double exact = bisect(sc.reference, p, 0.0, sc.duration);
      EXPECT_NEAR(e.t, exact, 1e-9) << "mode " << e.id + 1;
      switch_t.push_back(e.t);
      // The next step resumes the dt grid at the next multiple.
      const double t_cross = sim.time();
      sim.step();
      EXPECT_TRUE(sim.at_grid());
      EXPECT_EQ(sim.time(), static_cast<double>(sim.grid_index()) * sc.dt);
      EXPECT_GT(sim.time(), t_cross);
      EXPECT_LE(sim.time() - t_cross, sc.dt);
    }
    x_before = sim.point().x;
  }
  ASSERT_EQ(switch_t.size(), 2u);
  EXPECT_LT(switch_t[0], 60.0);  // inside the transition
  EXPECT_GT(switch_t[1], 60.0);  // in the cruise
}

TEST(PositionMode, TimeAndPositionModesMix) {
  Scenario sc = on_reference();
  sc.initial.estimate_ratio = 0.9;
  // x_m: 600 m near t = 42 s, 1500 m at 67.5 s, t = 80 s at 2000 m, 2800 m at 100 s.
  sc.modes = {paper_mode(), position_mode(600, 9.12e-6), position_mode(1500, 1.12e-6, 0.2), time_mode(80, 2e-6),
              position_mode(2800, 1.12e-6, -0.1)};
  ASSERT_TRUE(validate(sc).empty());
  const std::vector<ModeSwitch> s = run_checking_modes(sc);
  ASSERT_EQ(s.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(s[i].mode, i + 1);
  EXPECT_EQ(s[2].t, 80.0);  // the time start, exactly, on the grid
  EXPECT_TRUE(s[2].on_grid);
  EXPECT_EQ(s[2].text, "mode 4 from t = 80 s");
  for (int i : {0, 1, 3}) {
    const double p = *sc.modes[s[i].mode].at_position;
    EXPECT_GE(s[i].x, p);
    EXPECT_LT(s[i].x_before, p);
    EXPECT_LT(s[i].x - p, 1e-6);  // landed on it (40 m/s x tol)
  }
  EXPECT_EQ(s[0].text.rfind("mode 2 at x = 600", 0), 0u) << s[0].text;
}

TEST(PositionMode, RampFollowsThePosition) {
  Scenario sc = on_reference();
  sc.initial.estimate_ratio = 0.9;
  ModeSpec slope = position_mode(500, 1.12e-6, 0.5);
  slope.ramp[kTheta] = 400;  // a 400 m train entering the slope
  sc.modes = {paper_mode(), slope};
  sc.duration = 70;
  Simulation sim(sc);
  std::vector<double> checked;  // the positions where chi was checked
  bool landed_on_end = false;
  double x_before = sim.point().x;
  while (!sim.done()) {
    sim.step();
    const Segment& seg = sim.segment();
    const double x = sim.point().x, t = sim.time();
    if (seg.mode == 1 && x < 900) {
      ASSERT_EQ(seg.ramp[kTheta], 400);
      const double chi = seg.indicator(kTheta, t, x);
      EXPECT_GT(chi, 0.0);
      EXPECT_LE(chi, 1.0);
      for (double at : {550.0, 700.0, 850.0})
        if (x >= at && x_before < at) {
          EXPECT_DOUBLE_EQ(chi, (x - 500) / 400);
          EXPECT_NEAR(chi, (at - 500) / 400, 0.1 / 400);  // 40 m/s x 1 ms beyond it at most
          checked.push_back(at);
        }
    }
    if (x >= 900) {
      EXPECT_EQ(seg.ramp[kTheta], 0.0);
      EXPECT_EQ(seg.indicator(kTheta, t, x), 1.0);
      if (x_before < 900) landed_on_end = x - 900 < 1e-6;
    }
    x_before = x;
  }
  EXPECT_EQ(checked.size(), 3u);
  EXPECT_TRUE(landed_on_end);
}

// Since x is a state, the ramp must be evaluated at each RK4 stage's x: with it, the run across
// the ramp converges at fourth order; with chi frozen at the step's start it is first order.
TEST(PositionMode, RampByPositionKeepsRk4FourthOrder) {
  auto final_state = [](double dt) {
    Scenario sc = on_reference();
    sc.initial.estimate_ratio = 0.9;  // the law and the plant disagree: chi matters
    ModeSpec slope = position_mode(500, 1.12e-6, 0.5);
    slope.ramp[kTheta] = 400;
    sc.modes = {paper_mode(), slope};
    sc.duration = 30;  // ends inside the ramp: x_m(30) = 800 m
    sc.reference = {0.0, {{0, 20, 0, 40}}};
    sc.dt = dt;
    sc.output_every = 8.0;
    Simulation sim(sc);
    while (!sim.done()) sim.step();
    EXPECT_EQ(sim.segment().mode, 1);
    EXPECT_GT(sim.segment().ramp[kTheta], 0.0);
    const ModeEstimates m = sim.mode_estimates(1);
    return Eigen::Vector3d(sim.point().x, sim.point().v, m.vartheta * 1e3);
  };
  const Eigen::Vector3d ref = final_state(1.0 / 1024);
  const double e1 = (final_state(1.0 / 16) - ref).norm();
  const double e2 = (final_state(1.0 / 32) - ref).norm();
  const double e3 = (final_state(1.0 / 64) - ref).norm();
  std::printf("ramp by position, RK4 error ratios when dt halves: %.2f %.2f (errors %.3e %.3e %.3e)\n", e1 / e2,
              e2 / e3, e1, e2, e3);
  EXPECT_NEAR(e1 / e2, 16.0, 3.0);
  EXPECT_NEAR(e2 / e3, 16.0, 3.0);
}

TEST(PositionMode, NeverReachedNeverStarts) {
  Scenario sc = on_reference();
  sc.initial.estimate_ratio = 0.9;
  sc.reference = {0.0, {{0, 40, 0, 20}, {60, 100, 20, 0}}};  // stops at x = 1200 m
  sc.modes = {paper_mode(), position_mode(1300, 9.12e-6)};
  sc.duration = 150;
  Simulation sim(sc);
  const ModeEstimates before = sim.mode_estimates(1);
  while (!sim.done()) {
    sim.step();
    ASSERT_EQ(sim.segment().mode, 0);
    for (const SimEvent& e : sim.take_events()) EXPECT_NE(e.kind, SimEvent::Kind::mode);
  }
  EXPECT_EQ(sim.status().state, RunState::finished);
  EXPECT_NEAR(sim.point().x, 1200, 0.01);
  const ModeEstimates after = sim.mode_estimates(1);  // never integrated
  EXPECT_EQ(after.c, before.c);
  EXPECT_EQ(after.rho, before.rho);
}

TEST(PositionMode, RollingBackLeavesTheRegion) {
  Scenario sc = on_reference();
  sc.initial.estimate_ratio = 0.9;
  // Forward to a peak of about 1081 m at t = 80 s, then back through the start: 0 m at 140 s.
  sc.reference = {0.0, {{0, 40, 0, 20}, {60, 100, 20, -20}}};
  ModeSpec slope = position_mode(1000, 1.12e-6, 0.3);
  slope.ramp[kTheta] = 50;  // its end (1050 m) crossed forward and back as well
  sc.modes = {paper_mode(), slope};
  sc.duration = 140;
  const std::vector<ModeSwitch> s = run_checking_modes(sc);  // every step: mode and ramp by (t, x)
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].mode, 1);
  EXPECT_GE(s[0].x, 1000);
  EXPECT_LT(s[0].x_before, 1000);
  EXPECT_EQ(s[1].mode, 0);
  EXPECT_LT(s[1].x, 1000);
  EXPECT_GE(s[1].x_before, 1000);
  EXPECT_GT(s[1].t, 80);
  EXPECT_EQ(s[1].text.rfind("mode 1 at x = ", 0), 0u) << s[1].text;
}

TEST(PositionMode, RampStateFollowsThePositionBothWays) {
  Scenario sc = on_reference();
  sc.initial.estimate_ratio = 0.9;
  sc.reference = {0.0, {{0, 40, 0, 20}, {60, 100, 20, -20}}};
  ModeSpec slope = position_mode(1000, 1.12e-6, 0.3);
  slope.ramp[kTheta] = 50;
  sc.modes = {paper_mode(), slope};
  sc.duration = 140;
  Simulation sim(sc);
  int ramp_end_crossings = 0;
  bool ramping_before = false;
  int mode_before = 0;
  while (!sim.done()) {
    sim.step();
    const int mode = sim.segment().mode;
    const bool ramping = mode == 1 && sim.segment().ramp[kTheta] > 0;
    if (mode == 1) {
      EXPECT_EQ(ramping, sim.point().x < 1050) << "t = " << sim.time();
    }
    if (mode == 1 && mode_before == 1 && ramping != ramping_before) {
      ++ramp_end_crossings;
      EXPECT_NEAR(sim.point().x, 1050, 1e-6);  // landed on the ramp's end
    }
    ramping_before = ramping;
    mode_before = mode;
  }
  EXPECT_EQ(ramp_end_crossings, 2);  // past the end, then back into the ramp
}

// A session replays bit for bit from its commands as a schedule (what the server's export
// and hstsim run do), also when a command falls on a crossing located inside a step.
TEST(PositionMode, LiveCommandsAtACrossingReplayBitForBit) {
  Scenario base = on_reference();
  base.initial.estimate_ratio = 0.9;
  ModeSpec slope = position_mode(1500, 1.12e-6, 0.4);
  slope.ramp[kTheta] = 400;
  base.modes.insert(base.modes.begin() + 2, slope);  // 600 m, 1500 m (ramp to 1900 m), 2345.68 m
  ASSERT_TRUE(validate(base).empty());
  std::vector<ScheduledCommand> log;
  std::vector<StepPoint> live_points;
  Simulation live(base);
  int gains_sent = 0;
  while (!live.done()) {
    live.step();
    bool switched = false;
    for (const SimEvent& e : live.take_events()) switched |= e.kind == SimEvent::Kind::mode;
    if (switched || live.steps() == 33333) {  // on every crossing, and once on the grid
      GainUpdate g;
      g.r2 = 2.0 + 0.1 * ++gains_sent;
      ASSERT_FALSE(live.apply(g));
      log.push_back({live.time(), g});
    }
    if (live.at_output()) live_points.push_back(live.point());
  }
  ASSERT_EQ(gains_sent, 4);  // three mode starts, one grid step
  Scenario replay = base;
  std::stable_sort(log.begin(), log.end(), [](const auto& a, const auto& b) { return a.at < b.at; });
  replay.schedule = log;
  ASSERT_TRUE(validate(replay).empty());
  Simulation again(replay);
  std::vector<StepPoint> replay_points;
  while (!again.done()) {
    again.step();
    if (again.at_output()) replay_points.push_back(again.point());
  }
  ASSERT_EQ(replay_points.size(), live_points.size());
  for (std::size_t i = 0; i < live_points.size(); ++i) {
    const StepPoint &a = live_points[i], &b = replay_points[i];
    ASSERT_TRUE(a.t == b.t && a.x == b.x && a.v == b.v && a.F == b.F && a.z2 == b.z2) << "t = " << a.t;
  }
}

TEST(PositionMode, ValidationNamesTheField) {
  auto first_error = [](std::vector<ModeSpec> modes) {
    Scenario sc;
    sc.modes = std::move(modes);
    const std::vector<Error> e = validate(sc);
    return e.empty() ? std::string("none") : e.front().path + ": " + e.front().message;
  };
  EXPECT_EQ(first_error({paper_mode(), position_mode(500), position_mode(400)}).rfind("modes[2].at_position: must be increasing", 0), 0u)
      << first_error({paper_mode(), position_mode(500), position_mode(400)});
  EXPECT_EQ(first_error({position_mode(0)}).rfind("modes[0].at_position:", 0), 0u);
  ModeSpec both = position_mode(100);
  both.from = 5;
  EXPECT_EQ(first_error({paper_mode(), both}).rfind("modes[1].from: a mode starts at a time", 0), 0u);
  ModeSpec long_ramp = position_mode(100);
  long_ramp.ramp[kTheta] = 500;
  EXPECT_EQ(first_error({paper_mode(), long_ramp, position_mode(400)}).rfind("modes[1].ramp.theta: ramp must end", 0), 0u);
  // Each kind in its own order: a time start after a position start is fine.
  EXPECT_EQ(first_error({paper_mode(), position_mode(500), time_mode(10, 2e-6), position_mode(600)}), "none");
  ModeSpec nan_at = position_mode(std::nan(""));
  EXPECT_EQ(first_error({paper_mode(), nan_at}).rfind("modes[1].at_position: must be a finite number", 0), 0u);
}

}  // namespace
}  // namespace hstsim
