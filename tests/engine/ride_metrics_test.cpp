// The energy, comfort and stop metrics against cases worked out by hand (engine/MODEL.md,
// "Energy, comfort and stops").
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/core/run_metrics.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim {
namespace {

StepPoint at(double t, double x, double v, double F) {
  StepPoint p;
  p.t = t;
  p.x = x;
  p.v = v;
  p.F = F;
  return p;
}

/// Position and speed at t of a run at v0 that brakes at `decel` to rest at x_stop at t_stop,
/// stands for `dwell` and moves off at decel / 2.
void stop_at(double t, double x_stop, double t_stop, double v0, double decel, double dwell, double& x, double& v) {
  const double t_brake = t_stop - v0 / decel;
  if (t < t_brake) v = v0, x = x_stop - v0 * v0 / (2.0 * decel) - v0 * (t_brake - t);
  else if (t < t_stop) v = v0 - decel * (t - t_brake), x = x_stop - 0.5 * v * v / decel;
  else if (t < t_stop + dwell) v = 0.0, x = x_stop;
  else v = 0.5 * decel * (t - t_stop - dwell), x = x_stop + 0.25 * decel * (t - t_stop - dwell) * (t - t_stop - dwell);
}

// At 80 m/s on open, level, straight track the motors balance the resistance (1) of the paper's
// train, M (a + b v + c v^2); in 100 s it runs 8 km, so the wheel energy is that force times 8 km.
TEST(RideMetrics, ConstantSpeedOnTheFlatCostsTheResistanceTimesTheDistance) {
  const ModeSpec mode = paper_mode();
  const double M = 4.0e5, v = 80.0;
  const double resistance = M * (mode.a + mode.b * v + mode.c * v * v);  // N
  MetricsAccumulator acc;
  acc.set_efficiencies(0.85, 0.7);
  const double h = 1e-3;
  for (int k = 0; k <= 100000; ++k) acc.add(at(k * h, v * k * h, v, resistance), k == 0 ? 0.0 : h);
  const RunMetrics m = acc.result();
  const double expected_kwh = resistance * 8000.0 / 3.6e6;
  EXPECT_NEAR(m.traction_energy_kwh, expected_kwh, 1e-6 * expected_kwh);
  EXPECT_EQ(m.braking_energy_kwh, 0.0);
  EXPECT_NEAR(m.energy_drawn_kwh, expected_kwh / 0.85, 1e-6 * expected_kwh);
  EXPECT_EQ(m.energy_returned_kwh, 0.0);
  EXPECT_NEAR(m.distance_km, 8.0, 1e-9);
  EXPECT_NEAR(m.energy_net_kwh_per_km, expected_kwh / 0.85 / 8.0, 1e-6 * expected_kwh);
  EXPECT_EQ(m.max_abs_jerk, 0.0);
  EXPECT_TRUE(m.stations.empty());
  EXPECT_TRUE(std::isnan(m.worst_delay_s));
}

// Braking at 0.5 m/s^2 from 20 m/s to rest with no resistance: the motors take the kinetic
// energy M v^2 / 2 = 8e7 J = 22.2 kWh at the wheel, and 60 % of it goes back to the line.
TEST(RideMetrics, BrakingReturnsTheRegenerationShareOfTheKineticEnergy) {
  const double M = 4.0e5, decel = 0.5, v0 = 20.0, h = 1e-3;
  MetricsAccumulator acc;
  acc.set_efficiencies(0.9, 0.6);
  // 10 s at 20 m/s against 10 kN, then the brake.
  const double push = 1.0e4;
  int k = 0;
  double x = 0.0;
  for (; k <= 10000; ++k) acc.add(at(k * h, v0 * k * h, v0, push), k == 0 ? 0.0 : h);
  x = v0 * 10.0;
  for (int i = 1; i <= 40000; ++i) {
    const double s = i * h;
    const double v = v0 - decel * s;
    acc.add(at(10.0 + s, x + v0 * s - 0.5 * decel * s * s, v, -M * decel), h);
  }
  const RunMetrics m = acc.result();
  const double braking_kwh = 0.5 * M * v0 * v0 / 3.6e6;
  const double traction_kwh = push * v0 * 10.0 / 3.6e6;
  // The step from +push to -M decel at t = 10 s falls inside one trapezoid.
  const double seam = 0.5 * (push + M * decel) * v0 * h / 3.6e6;
  EXPECT_NEAR(m.braking_energy_kwh, braking_kwh, seam);
  EXPECT_NEAR(m.traction_energy_kwh, traction_kwh, seam);
  EXPECT_NEAR(m.energy_returned_kwh, 0.6 * m.braking_energy_kwh, 1e-12);
  EXPECT_NEAR(m.energy_drawn_kwh, m.traction_energy_kwh / 0.9, 1e-12);
  EXPECT_NEAR(m.energy_net_kwh, traction_kwh / 0.9 - 0.6 * braking_kwh, 2 * seam);
  EXPECT_NEAR(m.distance_km, (200.0 + 400.0) / 1000.0, 1e-9);
  EXPECT_LT(m.energy_net_kwh, 0.0);  // the brake returns more than the cruise drew
}

// The line's transitions: acceleration (dv / T)(1 - cos(2 pi t / T)), so the jerk is
// (2 pi dv / T^2) sin(2 pi t / T), at most 2 pi dv / T^2 (engine/core/line_reference.hpp).
TEST(RideMetrics, RaisedCosineSpeedChangeHasItsKnownPeakJerk) {
  const double dv = 10.0, T = 20.0, h = 1e-3;
  const double w = 2.0 * std::numbers::pi / T;
  MetricsAccumulator acc;
  for (int k = 0; k <= 30000; ++k) {
    const double t = k * h;
    const double s = std::min(t, T);
    const double v = 5.0 + dv / T * (s - std::sin(w * s) / w);
    acc.add(at(t, 0.0, v, 0.0), k == 0 ? 0.0 : h);
  }
  const RunMetrics m = acc.result();
  const double peak = 2.0 * std::numbers::pi * dv / (T * T);  // 0.157 m/s^3
  EXPECT_NEAR(m.max_abs_jerk, peak, 1e-3 * peak);
  // Over [0, T] the RMS of a full sine is peak / sqrt 2; the 10 s at constant speed after it
  // dilute it by sqrt(T / 30 s).
  EXPECT_NEAR(m.rms_jerk, peak / std::sqrt(2.0) * std::sqrt(T / 30.0), 3e-3 * peak);
  EXPECT_EQ(m.jerk_above_comfort_s, 0.0);
  // |sin| > 1/2 two thirds of the time: 2 T / 3.
  MetricsAccumulator strict;
  strict.set_comfort_jerk(0.5 * peak);
  for (int k = 0; k <= 30000; ++k) {
    const double t = k * h;
    const double s = std::min(t, T);
    strict.add(at(t, 0.0, 5.0 + dv / T * (s - std::sin(w * s) / w), 0.0), k == 0 ? 0.0 : h);
  }
  EXPECT_NEAR(strict.result().jerk_above_comfort_s, 2.0 * T / 3.0, 0.2);
}

// The reference brakes at 1 m/s^2 from 10 m/s to rest at the stop, 1000 m, at t = 50 s and
// stands 60 s; the train brakes the same way but comes to rest 3 m beyond the mark at t = 52 s,
// stands 30 s, and leaves. Neither reaches the next stop.
TEST(RideMetrics, StopOffsetByAKnownDistance) {
  MetricsAccumulator acc;
  acc.set_stations({1000.0, 2000.0});
  const double h = 1e-3;
  for (int k = 0; k <= 100000; ++k) {
    const double t = k * h;
    StepPoint p = at(t, 0.0, 0.0, 0.0);
    stop_at(t, 1003.0, 52.0, 10.0, 1.0, 30.0, p.x, p.v);
    stop_at(t, 1000.0, 50.0, 10.0, 1.0, 60.0, p.xm, p.vm);
    acc.add(p, k == 0 ? 0.0 : h);
  }
  const RunMetrics m = acc.result();
  ASSERT_EQ(m.stations.size(), 2u);
  const StationMetrics& s = m.stations[0];
  EXPECT_EQ(s.position, 1000.0);
  // At rest means below 0.01 m/s: 10 ms before the exact stop, 5e-5 m short of it, for the
  // train and the reference alike.
  EXPECT_NEAR(s.arrival, 52.0, 0.011);
  EXPECT_NEAR(s.reference_arrival, 50.0, 0.011);
  EXPECT_NEAR(s.delay, 2.0, 1e-9);
  EXPECT_NEAR(s.stop_error, 3.0, 1e-4);
  EXPECT_NEAR(s.dwell, 30.03, 0.002);  // from 51.99 s to 82.02 s, when it passes 0.01 m/s again
  EXPECT_TRUE(std::isnan(m.stations[1].arrival));
  EXPECT_EQ(m.stations_missed, 1);
  EXPECT_NEAR(m.worst_delay_s, 2.0, 1e-9);
  EXPECT_NEAR(m.worst_stop_error_m, 3.0, 1e-4);
}

TEST(RideMetrics, BadEfficienciesAndComfortLimitNameTheirField) {
  Scenario sc;
  sc.train.traction_efficiency = 0.0;
  sc.train.regen_efficiency = 1.5;
  sc.limits.comfort_jerk = -1.0;
  const std::vector<Error> errors = validate(sc);
  auto has = [&](const std::string& path, const std::string& message) {
    for (const Error& e : errors)
      if (e.path == path && e.message == message) return true;
    return false;
  };
  EXPECT_TRUE(has("train.traction_efficiency", "must be in (0, 1]"));
  EXPECT_TRUE(has("train.regen_efficiency", "must be in [0, 1]"));
  EXPECT_TRUE(has("limits.comfort_jerk", "must be > 0"));
  EXPECT_EQ(errors.size(), 3u);
}

}  // namespace
}  // namespace hstsim
