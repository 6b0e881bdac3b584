#include "server/render/track_figure.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "server/codec/scenario_request.hpp"

namespace hstsim::render {
namespace {

TEST(TrackFigure, PanelListsParseWithTheDefault) {
  EXPECT_EQ(parse_track_panels(""), (std::vector<TrackPanel>{TrackPanel::distance, TrackPanel::error}));
  EXPECT_EQ(parse_track_panels(" force , healthy"), (std::vector<TrackPanel>{TrackPanel::force, TrackPanel::healthy}));
  EXPECT_EQ(parse_track_panels("distance,error,speed_error,force,healthy").size(), 5u);
  try {
    parse_track_panels("distance,speed");
    FAIL() << "accepted an unknown panel";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"speed\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_track_panels("error,error"), std::invalid_argument);
  EXPECT_THROW(parse_track_panels("error,"), std::invalid_argument);
}

TEST(TrackFigure, IntervalsOfPaperCase2NameItsModesAndFaults) {
  const Scenario sc = codec::load_scenario("paper-case2");
  const std::vector<Interval> iv = scenario_intervals(sc, sc.duration);
  std::vector<std::string> modes, faults;
  for (const Interval& i : iv) (i.kind == Interval::Kind::mode ? modes : faults).push_back(i.label);
  EXPECT_EQ(modes, (std::vector<std::string>{"M1", "M2: tunnel", "M3: slope+curve", "M4"}));
  EXPECT_EQ(faults, (std::vector<std::string>{"motor 1: stuck at 200 kN", "motor 1: time-varying force", "motor 1: dead (0 N)"}));
  EXPECT_DOUBLE_EQ(iv[1].t0, 400.0);
  EXPECT_DOUBLE_EQ(iv[1].t1, 800.0);
  EXPECT_DOUBLE_EQ(iv.back().t1, sc.duration);  // an open-ended fault is clipped to the run
}

TEST(TrackFigure, ModesByPositionAreBandsWhereTheRecordedTrainWasInTheirRegion) {
  Scenario sc = codec::load_scenario("paper-case1");
  sc.modes.resize(1);
  ModeSpec slope = sc.modes[0];
  slope.theta_deg = 0.5;
  slope.at_position = 100.0;
  sc.modes.push_back(slope);
  ASSERT_TRUE(has_position_modes(sc));
  // Forward past 100 m at t = 3 s, back below it at t = 6 s, forward again at t = 8 s.
  const std::vector<double> t = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  const std::vector<double> x = {0, 40, 90, 100, 130, 110, 99, 95, 120, 150};
  std::vector<Interval> modes;
  for (const Interval& i : scenario_intervals(sc, 100.0, t, x))
    if (i.kind == Interval::Kind::mode) modes.push_back(i);
  ASSERT_EQ(modes.size(), 4u);
  const double expect[4][2] = {{0, 3}, {3, 6}, {6, 8}, {8, 9}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(modes[k].t0, expect[k][0]) << k;
    EXPECT_EQ(modes[k].t1, expect[k][1]) << k;
    EXPECT_EQ(modes[k].label, k % 2 ? "M2: slope" : "M1") << k;
  }
  // Without the recorded positions there is nothing to tell: no bands (and no guess).
  for (const Interval& i : scenario_intervals(sc, 100.0)) EXPECT_NE(i.kind, Interval::Kind::mode);
  // Bands end where the recording does, not at the run's planned end.
  EXPECT_EQ(scenario_intervals(sc, 100.0, {0, 1}, {0, 10}).back().t1, 1.0);
}

TEST(TrackFigure, PanelsNameTheColumnsTheyRead) {
  const TrackColumnSet d = track_panel_columns(parse_track_panels(""));
  EXPECT_TRUE(d.x && d.xm && d.e);
  EXPECT_FALSE(d.ev || d.F || d.nu0 || d.health);
  const TrackColumnSet h = track_panel_columns({TrackPanel::healthy, TrackPanel::force});
  EXPECT_TRUE(h.health && h.F && h.nu0);
  EXPECT_FALSE(h.x || h.e);
}

TEST(TrackFigure, OnlyTheWindowIsCopiedWithOneSampleEachSide) {
  SessionTrack s;
  RunTrack& c = s.runs.emplace_back();
  for (int i = 0; i <= 1000; ++i) {
    StepPoint p;
    p.t = i;
    p.x = 1000.0 * i;
    p.xm = p.x + 1;
    p.e = -1;
    p.F = 2000.0;
    c.append(p, track_panel_columns({TrackPanel::distance, TrackPanel::force}));
  }
  const Figure f = build_track_figure(s, {TrackPanel::distance, TrackPanel::force, TrackPanel::healthy}, 100.5, 200.5);
  ASSERT_EQ(f.panels.size(), 3u);
  const Series& x = f.panels[0].series[0];
  EXPECT_EQ(x.t.size(), 102u);  // 100 .. 201
  EXPECT_DOUBLE_EQ(x.t.front(), 100.0);
  EXPECT_DOUBLE_EQ(x.v.front(), 100.0);  // km
  EXPECT_DOUBLE_EQ(f.panels[1].series[0].v.front(), 2.0);  // kN
  EXPECT_TRUE(f.panels[2].series[0].t.empty());  // health was not recorded
  EXPECT_TRUE(c.e.empty());                       // nor the error
  EXPECT_DOUBLE_EQ(f.t0, 100.5);
  EXPECT_DOUBLE_EQ(f.t1, 200.5);
  EXPECT_THROW(build_track_figure(s, {TrackPanel::error}, 5.0, 5.0), std::invalid_argument);
  EXPECT_THROW(build_track_figure(SessionTrack{}, {TrackPanel::error}, 0.0, 5.0), std::invalid_argument) << "no run";
}

}  // namespace
}  // namespace hstsim::render
