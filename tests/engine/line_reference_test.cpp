// The reference a line makes (engine/core/line_reference.hpp): checked against the sections
// themselves at every 0.1 s sample and at both ends of every transition: never above the limit
// under the train, within the acceleration, deceleration and jerk limits, x_m, x_m', x_m''
// continuous, at rest at each station for its dwell, at the terminus for good.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "line_fixtures.hpp"

namespace hstsim {
namespace {

using fixtures::kKmh;
using fixtures::section;
using fixtures::station;

/// Every check of the file's comment, for one line and one train length.
/// `every_cruise_at_cap`: no cruise below the cap where it runs (what the level solve gives; a
/// merged block may cruise below its cap).
void expect_plan_keeps_the_rules(const LineSpec& line, double length, const LineExpansion& e, bool every_cruise_at_cap) {
  const ReferenceProfile p(e.reference);
  const DrivingSpec& d = line.driving;
  ASSERT_EQ(e.station_arrivals.size(), line.stations.size());
  ASSERT_EQ(e.station_departures.size(), line.stations.size());

  // Instants: every output sample, every transition's ends and a hair either side of them.
  std::vector<double> times;
  for (double t = 0.0; t <= e.arrival_time + 120.0; t += 0.1) times.push_back(t);
  for (const ReferenceTransition& tr : e.reference.transitions)
    for (double t : {tr.t0, tr.t1}) {
      times.push_back(t);
      times.push_back(std::nextafter(t, -1.0));
      times.push_back(std::nextafter(t, 1e300));
    }
  int violations = 0;
  for (double t : times) {
    const ReferencePoint r = p.at(t);
    const double lim = fixtures::limit_under_train(line, r.x, length);
    if (r.v > lim + 1e-9 || r.v < -1e-12 || r.a > d.max_acceleration * (1 + 1e-12) ||
        -r.a > d.max_deceleration * (1 + 1e-12)) {
      if (++violations < 5)
        ADD_FAILURE() << "t = " << t << " s: x = " << r.x << " m, v = " << r.v / kKmh << " km/h (limit "
                      << lim / kKmh << "), a = " << r.a;
    }
  }
  EXPECT_EQ(violations, 0);

  // Jerk: the closed form's peak 2 pi |dv| / T^2 of each transition, and finite differences of
  // x_m'' inside it (the third derivative is continuous too: 0 at both ends).
  for (const ReferenceTransition& tr : e.reference.transitions) {
    const double T = tr.t1 - tr.t0, dv = std::abs(tr.v1 - tr.v0);
    EXPECT_LE(2 * std::numbers::pi * dv / (T * T), d.max_jerk * (1 + 1e-12)) << "transition at " << tr.t0;
    const double h = 1e-3;
    for (int k = 1; k < 20; ++k) {
      const double t = tr.t0 + T * k / 20.0;
      const double jerk = (p.at(t + h).a - p.at(t - h).a) / (2 * h);
      EXPECT_LE(std::abs(jerk), d.max_jerk * (1 + 1e-5)) << "t = " << t;
    }
  }

  // Continuity across every breakpoint: the jump over [t - h, t + h] is what the bounded next
  // derivative allows, nothing more.
  for (double t : p.breakpoints()) {
    const double h = 1e-6;
    const ReferencePoint a = p.at(t - h), b = p.at(t + h);
    EXPECT_NEAR(a.x, b.x, 2 * h * 100.0 + 1e-9) << "x_m at " << t;
    EXPECT_NEAR(a.v, b.v, 2 * h * 1.0 + 1e-12) << "x_m' at " << t;
    EXPECT_NEAR(a.a, b.a, 2 * h * d.max_jerk + 1e-12) << "x_m'' at " << t;
  }

  // No speed left unused: a cruise of any length between two transitions is at the cap where it
  // runs (a block below its cap has no room for a cruise: its transitions fill it).
  const std::vector<ReferenceTransition>& trs = e.reference.transitions;
  for (std::size_t k = 0; every_cruise_at_cap && k + 1 < trs.size(); ++k) {
    if (trs[k].v1 == 0.0 || trs[k + 1].t0 - trs[k].t1 < 1e-3) continue;
    const double mid = 0.5 * (trs[k].t1 + trs[k + 1].t0);
    EXPECT_NEAR(trs[k].v1, fixtures::limit_under_train(line, p.at(mid).x, length), 1e-9)
        << "cruise from t = " << trs[k].t1 << " to " << trs[k + 1].t0 << " s";
  }

  // Stations: at rest at the position (to 1e-6 m) from arrival to departure; the terminus for good.
  for (std::size_t k = 0; k < line.stations.size(); ++k) {
    const double arr = e.station_arrivals[k];
    const double dep = std::isinf(e.station_departures[k]) ? arr + 3600.0 : e.station_departures[k];
    if (k + 1 < line.stations.size()) {
      EXPECT_NEAR(dep - arr, line.stations[k].dwell, 1e-9) << "station " << k;
    }
    for (double t = arr; t <= dep; t += std::max(0.05, (dep - arr) / 50)) {
      const ReferencePoint r = p.at(t);
      EXPECT_NEAR(r.x, line.stations[k].position, 1e-6) << "station " << k << " at t = " << t;
      EXPECT_EQ(r.v, 0.0) << "station " << k << " at t = " << t;
      EXPECT_EQ(r.a, 0.0) << "station " << k << " at t = " << t;
    }
    // And it moves in between: it left (the next sample after departure is beyond the station).
    if (k + 1 < line.stations.size()) {
      EXPECT_GT(p.at(dep + 1.0).x, line.stations[k].position);
    }
  }
  EXPECT_EQ(e.arrival_time, e.station_arrivals.back());
}

void expect_reference_keeps_the_rules(const LineSpec& line, double length) {
  TrainSpec train;
  train.length = length;
  expect_plan_keeps_the_rules(line, length, expand_line(line, train), true);
}

TEST(LineReference, KeepsEveryRuleOnTheSyntheticLine) {
  expect_reference_keeps_the_rules(fixtures::synthetic_20km(), 400.0);
}

TEST(LineReference, KeepsEveryRuleWithAMarginAStopInTheMiddleAndALongTrain) {
  LineSpec l = fixtures::synthetic_20km();
  l.stations.insert(l.stations.begin() + 1, station("Halt", 8.4, 45));
  l.driving.speed_margin = 2.0;
  l.driving.max_jerk = 0.25;
  l.driving.max_deceleration = 0.7;
  expect_reference_keeps_the_rules(l, 800.0);
}

TEST(LineReference, KeepsEveryRuleWhereTheJerkSetsATransitionsLength) {
  // 300 -> 297 -> 300 km/h: dv = 0.83 m/s, below pi a^2 / (2 j) = 0.98 m/s: the jerk limit sets T.
  LineSpec l;
  l.sections = {section(0, 30, 300), section(30, 40, 297), section(40, 70, 300)};
  l.stations = {station("A", 0, 0), station("B", 70, 0)};
  expect_reference_keeps_the_rules(l, 400.0);
  const LineExpansion e = expand_line(l, TrainSpec{});
  ASSERT_EQ(e.reference.transitions.size(), 4u);
  const ReferenceTransition& fall = e.reference.transitions[1];
  EXPECT_NEAR(fall.t1 - fall.t0, std::sqrt(2 * std::numbers::pi * 3 * kKmh / 0.4), 1e-12);
}

TEST(LineReference, ShortSectionsAndShortRunsGetTheSpeedTheyHaveRoomFor) {
  LineSpec l;
  // 300 m of 200 km/h between slow stretches, then two stations 700 m apart.
  l.sections = {section(0, 2, 100), section(2, 2.3, 200), section(2.3, 4.5, 100), section(4.5, 5.7, 300)};
  l.stations = {station("A", 0.1, 10), station("B", 5.0, 20), station("C", 5.7, 0)};
  expect_reference_keeps_the_rules(l, 200.0);
  TrainSpec train;
  train.length = 200.0;
  const LineExpansion e = expand_line(l, train);
  const ReferenceProfile p(e.reference);
  // From B to C no cruise is reached: the peak is the one speed whose rise and fall fill 700 m.
  double peak = 0.0;
  for (double t = e.station_departures[1]; t < e.station_arrivals[2]; t += 0.01) peak = std::max(peak, p.at(t).v);
  const double T = transition_duration(peak, 0.5, 0.4);
  EXPECT_LT(peak, 300 * kKmh);
  EXPECT_NEAR(peak * T, 700.0, 0.05) << "peak " << peak / kKmh << " km/h";
}

TEST(LineReference, RaisesOnlyOnceTheTailHasClearedARestriction) {
  LineSpec l;
  l.sections = {section(0, 10, 300), section(10, 11, 100), section(11, 30, 300)};
  l.stations = {station("A", 0, 0), station("B", 30, 0)};
  for (double length : {0.0 + 1.0, 400.0}) {
    TrainSpec train;
    train.length = length;
    const LineExpansion e = expand_line(l, train);
    const ReferenceProfile p(e.reference);
    for (double t = 0; t < e.arrival_time; t += 0.05) {
      const ReferencePoint r = p.at(t);
      if (r.x >= 10000 && r.x < 11000 + length) {
        EXPECT_LE(r.v, 100 * kKmh + 1e-9) << "x = " << r.x;
      }
    }
    // And not later than needed: the rise from 100 km/h starts where the tail leaves.
    const auto rise = std::find_if(e.reference.transitions.begin(), e.reference.transitions.end(),
                                   [](const ReferenceTransition& tr) { return tr.v0 == 100 * kKmh && tr.v1 > tr.v0; });
    ASSERT_NE(rise, e.reference.transitions.end());
    EXPECT_NEAR(p.at(rise->t0).x, 11000 + length, 1e-6) << "length " << length;
  }
}

TEST(LineReference, CruisesAtTheLimitWhereThereIsRoom) {
  LineSpec l;
  l.sections = {section(0, 50, 300)};
  l.stations = {station("A", 0, 0), station("B", 50, 0)};
  const LineExpansion e = expand_line(l, TrainSpec{});
  ASSERT_EQ(e.reference.transitions.size(), 2u);
  EXPECT_DOUBLE_EQ(e.reference.transitions[0].v1, 300 * kKmh);
  // Rise 0 -> 83.3 m/s at 0.5 m/s^2 (jerk 0.4 needs only 36 s): 333.3 s over 13.9 km, cruise
  // 22.2 km, fall 333.3 s.
  const double T = 2 * 300 * kKmh / 0.5;
  EXPECT_NEAR(e.reference.transitions[0].t1, T, 1e-9);
  EXPECT_NEAR(e.arrival_time, 2 * T + (50000 - 2 * 0.5 * 300 * kKmh * T) / (300 * kKmh), 1e-9);
}

// Lines drawn at random (fixed seed): short and long sections, limits from station throats to
// 350 km/h, 2-5 stations anywhere, driving limits and train lengths over their useful range. The
// planner's corner cases (slivers, blocks with no room, stops inside restrictions, neighbours
// that lower each other) are met here rather than guessed.
TEST(LineReference, KeepsEveryRuleOnRandomLines) {
  std::mt19937 rng(20261215);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const double limits_kmh[] = {40, 80, 120, 160, 200, 230, 250, 300, 350};
  for (int n = 0; n < 150; ++n) {
    LineSpec l;
    double x = 0.0;
    const int sections = 1 + static_cast<int>(uniform(0, 25));
    for (int i = 0; i < sections; ++i) {
      const double len = uniform(0, 1) < 0.3 ? uniform(1, 300) : uniform(300, 8000);
      LineSection s;
      s.from = x;
      s.to = x + len;
      s.speed_limit = limits_kmh[static_cast<int>(uniform(0, 9))] * kKmh;
      l.sections.push_back(s);
      x += len;
    }
    const int stations = 2 + static_cast<int>(uniform(0, 4));
    std::vector<double> at;
    for (int k = 0; k < stations; ++k) at.push_back(uniform(0, x));
    at.front() = uniform(0, 1) < 0.5 ? 0.0 : at.front();
    std::sort(at.begin(), at.end());
    at.erase(std::unique(at.begin(), at.end()), at.end());
    if (at.size() < 2) continue;
    for (double p : at) l.stations.push_back({"S" + std::to_string(l.stations.size()), p, uniform(0, 60)});
    l.driving.max_acceleration = uniform(0.2, 1.2);
    l.driving.max_deceleration = uniform(0.2, 1.2);
    l.driving.max_jerk = uniform(0.1, 1.0);
    l.driving.speed_margin = uniform(0, 1) < 0.5 ? 0.0 : uniform(0, 5);
    SCOPED_TRACE("line " + std::to_string(n));
    expect_reference_keeps_the_rules(l, uniform(20, 800));
    if (HasFailure()) break;
  }
}

// The merge that ends a level solve whose short neighbours keep lowering each other: real lines
// settle long before it (engine/MODEL.md, "Lines"), so it is forced here by merging after one
// sweep, on runs of short blocks; the rules still hold, and the merge did change some plans.
TEST(LineReference, MergingBlocksThatDoNotSettleKeepsEveryRule) {
  std::mt19937 rng(7);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  int changed = 0;
  for (int n = 0; n < 300; ++n) {
    LineSpec l;
    double x = 0.0;
    const int blocks = 2 + static_cast<int>(uniform(0, 12));
    for (int i = 0; i < blocks; ++i) {
      LineSection s;
      s.from = x;
      x += uniform(5, 400);
      s.to = x;
      s.speed_limit = uniform(5, 90);
      l.sections.push_back(s);
    }
    l.stations = {{"", 0.0, 0.0}, {"", x, 0.0}};
    const double length = uniform(1, 50);
    const std::vector<SpeedCap> caps = head_speed_caps(l, length);
    const PlannedReference merged = plan_reference(caps, l.stations, l.driving, 1);
    LineExpansion e;
    e.reference = merged.reference;
    e.station_arrivals = merged.arrivals;
    e.station_departures = merged.departures;
    e.arrival_time = merged.arrivals.back();
    SCOPED_TRACE("line " + std::to_string(n));
    expect_plan_keeps_the_rules(l, length, e, false);
    if (HasFailure()) break;
    if (!(merged.reference == plan_reference(caps, l.stations, l.driving).reference)) ++changed;
  }
  EXPECT_GT(changed, 10);
}

TEST(LineReference, IsDeterministic) {
  const LineSpec l = fixtures::synthetic_20km();
  EXPECT_EQ(expand_line(l, TrainSpec{}).reference, expand_line(l, TrainSpec{}).reference);
}

TEST(LineReference, HeadSpeedCapsHoldTheLowestLimitUnderTheTrain) {
  LineSpec l;
  l.sections = {section(0, 10, 300), section(10, 11, 100), section(11, 30, 250)};
  l.driving.speed_margin = 1.0;
  const std::vector<SpeedCap> caps = head_speed_caps(l, 400.0);
  ASSERT_EQ(caps.size(), 3u);
  EXPECT_EQ(caps[0], (SpeedCap{0, 10000, 300 * kKmh - 1}));
  EXPECT_EQ(caps[1], (SpeedCap{10000, 11400, 100 * kKmh - 1}));
  EXPECT_EQ(caps[2], (SpeedCap{11400, 30000, 250 * kKmh - 1}));
}

}  // namespace
}  // namespace hstsim
