// A line's modes by position (engine/core/line.hpp, line_modes()): theta from the gradient, D
// from the curvature, c times the tunnel factor, at the right positions, ramps over the train.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/core/mode_regions.hpp"
#include "line_fixtures.hpp"

namespace hstsim {
namespace {

using fixtures::section;

constexpr int kC = static_cast<int>(RampedParam::c);
constexpr int kTheta = static_cast<int>(RampedParam::theta);
constexpr int kD = static_cast<int>(RampedParam::D);

TEST(LineModes, EveryPositionIsInTheModeOfItsSection) {
  const LineSpec l = fixtures::synthetic_20km();
  const std::vector<ModeSpec> modes = line_modes(l, TrainSpec{});
  const ModeRegions regions(modes);
  const ModeSpec base = paper_mode();
  for (double x = 0.0; x < 20000.0; x += 7.3) {
    const LineSection* s = nullptr;
    for (const LineSection& sec : l.sections)
      if (sec.from <= x && x < sec.to) s = &sec;
    ASSERT_NE(s, nullptr);
    const ModeSpec& m = modes[static_cast<std::size_t>(regions.active(1e6, x))];
    // Hand values: atan(g / 1000) in degrees, D = 1746.4 / R (100 ft arc), c doubled in a tunnel.
    EXPECT_NEAR(m.theta_deg, std::atan(s->gradient_permille / 1000.0) * 180.0 / std::numbers::pi, 1e-12) << x;
    EXPECT_NEAR(m.D, s->curvature * 1746.375, 1e-3 * s->curvature) << x;
    EXPECT_EQ(m.c, s->tunnel ? 2.0 * base.c : base.c) << x;
    EXPECT_EQ(m.a, base.a);
    EXPECT_EQ(m.b, base.b);
  }
}

TEST(LineModes, OneModePerRunOfEqualTrackAndTheFirstByTime) {
  LineSpec l;
  // Speed limits alone do not make a new mode.
  l.sections = {section(0, 1, 300), section(1, 2, 200), section(2, 3, 200, 10), section(3, 3.2, 200, 10, 3000),
                section(3.2, 5, 200, 0, 0, true)};
  l.stations = {fixtures::station("A", 0, 0), fixtures::station("B", 5, 0)};
  const std::vector<ModeSpec> m = line_modes(l, TrainSpec{});
  ASSERT_EQ(m.size(), 4u);
  EXPECT_FALSE(m[0].at_position.has_value());
  EXPECT_EQ(m[0].from, 0.0);
  EXPECT_EQ(m[1].at_position, 2000.0);
  EXPECT_EQ(m[2].at_position, 3000.0);
  EXPECT_EQ(m[3].at_position, 3200.0);
  // Entering the slope from level track: theta ramps over the train's 400 m.
  EXPECT_EQ(m[1].ramp[kTheta], 400.0);
  // The curve is 200 m long: its D ramps over the run; theta stays (a step of 0).
  EXPECT_EQ(m[2].ramp[kD], 200.0);
  EXPECT_EQ(m[2].ramp[kTheta], 0.0);
  // Tunnel portal: c doubles, a step (a rise from 0 would be as far off as the step).
  EXPECT_EQ(m[3].ramp[kC], 0.0);
  EXPECT_EQ(m[3].c, 2.0 * paper_mode().c);
  // The modes pass the scenario's own validation.
  Scenario sc;
  sc.line = l;
  apply_line(sc, false);
  EXPECT_TRUE(validate(sc).empty()) << to_string(validate(sc).front());
}

TEST(LineModes, CurveResistanceMatchesTheRailwayRuleOfThumb) {
  // 0.004 D m/s^2 with D = 1746.4 / R: 712 / R N/kN against the 600 / R N/kN of the Chinese
  // traction rules (TB/T 1407) and Roeckl's 650 / (R - 55): within 20 % for R >= 1000 m.
  for (double R : {1000.0, 3000.0, 7000.0}) {
    const double n_per_kn = kCurvature * curvature_degree(1.0 / R) / kGravity * 1000.0;
    EXPECT_NEAR(n_per_kn * R, 712.0, 1.0);
    EXPECT_NEAR(n_per_kn / (600.0 / R), 1.0, 0.2);
    EXPECT_NEAR(n_per_kn / (650.0 / (R - 55.0)), 1.0, 0.2);
  }
}

TEST(LineModes, ApplyLineFillsModesReferenceStartAndDuration) {
  Scenario sc;
  sc.line = fixtures::synthetic_20km();
  apply_line(sc, false);
  const LineExpansion e = expand_line(*sc.line, sc.train);
  EXPECT_EQ(sc.modes, e.modes);
  EXPECT_EQ(sc.reference, e.reference);
  EXPECT_EQ(sc.initial.x, 200.0);
  EXPECT_EQ(sc.duration, e.arrival_time + 60.0);
  sc.duration = 123.0;
  apply_line(sc, true);
  EXPECT_EQ(sc.duration, 123.0);
}

}  // namespace
}  // namespace hstsim
