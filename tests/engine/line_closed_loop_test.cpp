// A closed-loop run on a line: the paper's adaptive controller (Theorem 1 settings of case 1)
// tracks the reference the line makes, through its slopes, curve and tunnel (modes by position),
// stands at the origin for its dwell and ends at rest at the terminus.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "line_fixtures.hpp"
#include "paper_cases.hpp"
#include "test_support.hpp"

namespace hstsim {
namespace {

TEST(LineClosedLoop, AdaptiveControllerTracksTheLineAndEndsAtRest) {
  Scenario sc = fixtures::paper_case(1);
  sc.name = "synthetic-20km";
  sc.disturbance = {{0, kInf, 100.0, Signal{{SignalTerm::sine(100, 0.03)}}}};
  sc.line = fixtures::synthetic_20km();
  apply_line(sc, false);
  sc.initial.x = sc.reference.x0;  // the train stands at the origin, on the reference
  ASSERT_TRUE(validate(sc).empty()) << to_string(validate(sc).front());
  const LineExpansion e = expand_line(*sc.line, sc.train);

  // The mode at every step is the one of the section under the head.
  const ModeRegions regions(sc.modes);
  int wrong_mode = 0;
  const fixtures::RunResult r = fixtures::run(sc, [&](const Simulation& sim) {
    if (sim.sample().mode != regions.active(sim.time(), sim.point().x)) ++wrong_mode;
  });
  EXPECT_EQ(r.status.state, RunState::finished) << r.status.reason;
  EXPECT_EQ(wrong_mode, 0);
  // The run visited every mode the line has.
  std::vector<bool> seen(sc.modes.size(), false);
  for (const Sample& s : r.samples) seen[static_cast<std::size_t>(s.mode)] = true;
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_TRUE(seen[i]) << "mode " << i;

  // Tracking: within 2 cm (4.9 mm when written) from the start and after 100 s (the estimates start at 90 %).
  EXPECT_LT(r.metrics.max_abs_e_after_100s, 0.02);
  EXPECT_LT(r.metrics.max_abs_e, 0.02);
  // At the origin for the dwell, at rest at the terminus to the end (60 s after arrival).
  for (const Sample& s : r.samples) {
    if (s.p.t < e.station_departures[0]) {
      EXPECT_NEAR(s.p.x, 200.0, 0.02) << "t = " << s.p.t;
    }
    if (s.p.t > e.arrival_time + 30.0) {
      EXPECT_NEAR(s.p.x, 19800.0, 0.01) << "t = " << s.p.t;
      EXPECT_NEAR(s.p.v, 0.0, 1e-3) << "t = " << s.p.t;
    }
  }
  EXPECT_NEAR(r.status.t, e.arrival_time + 60.0, 1e-9);

  // The stops as the ride metrics see them: both made, on time and on the mark to the tracking
  // error, the origin's dwell held until the reference leaves, the terminus held to the end.
  const RunMetrics& m = r.metrics;
  ASSERT_EQ(m.stations.size(), 2u);
  EXPECT_EQ(m.stations_missed, 0);
  EXPECT_EQ(m.stations[0].arrival, 0.0);
  EXPECT_EQ(m.stations[0].delay, 0.0);
  EXPECT_NEAR(m.stations[0].dwell, e.station_departures[0], 5.0);
  const StationMetrics& terminus = m.stations[1];
  EXPECT_NEAR(terminus.reference_arrival, e.arrival_time, 15.0);  // below 0.01 m/s before the exact end
  EXPECT_LT(std::abs(terminus.delay), 1.0);
  EXPECT_LT(std::abs(terminus.stop_error), 0.02);
  EXPECT_NEAR(terminus.arrival + terminus.dwell, r.status.t, 1e-6);
  EXPECT_LT(m.worst_stop_error_m, 0.02);
  // Energy: the climb and the runs take traction, the stops give braking energy back.
  EXPECT_GT(m.traction_energy_kwh, 0.0);
  EXPECT_GT(m.braking_energy_kwh, 0.0);
  EXPECT_DOUBLE_EQ(m.energy_returned_kwh, 0.7 * m.braking_energy_kwh);
  EXPECT_NEAR(m.distance_km, 19.6, 0.01);
  std::printf("synthetic-20km: arrival %.1f s, max|e| %.3g m, after 100 s %.3g m, final %.3g m\n", e.arrival_time,
              r.metrics.max_abs_e, r.metrics.max_abs_e_after_100s, r.metrics.final_abs_e);
  std::printf("synthetic-20km: terminus delay %.3g s, stop error %.3g m, origin dwell %.1f s, %.1f kWh drawn\n",
              terminus.delay, terminus.stop_error, m.stations[0].dwell, m.energy_drawn_kwh);
}

}  // namespace
}  // namespace hstsim
