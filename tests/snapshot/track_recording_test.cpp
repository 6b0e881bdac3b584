// The recording behind `hstsim snapshot`, called directly: the window with the step before it,
// only the columns the panels read, the faults scheduled and injected, a divergence marked.

#include "server/snapshot/track_recording.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <map>

#include "engine/core/line.hpp"
#include "engine/plugin/plugin_library.hpp"
#include "engine/runtime/headless_run.hpp"
#include "paper_cases.hpp"
#include "server/codec/comparison.hpp"
#include "server/codec/preset_library.hpp"
#include "server/render/renderer.hpp"
#include "png_image.hpp"

namespace hstsim::snapshot {
namespace {

using render::TrackPanel;

Scenario case1(double duration) {
  Scenario sc = fixtures::paper_case(1);
  sc.duration = duration;
  return sc;
}

/// A single run: a session of one, its run unnamed.
SessionRecording record_one(const Scenario& sc, const std::vector<TrackPanel>& panels, double from, double to) {
  SessionRecording r = record_session({{"", sc}}, panels, from, to);
  EXPECT_EQ(r.track.runs.size(), 1u);
  EXPECT_EQ(r.status.size(), 1u);
  return r;
}

TEST(TrackRecording, KeepsEveryStepOfTheWindowFromTheOneBeforeIt) {
  const SessionRecording r = record_one(case1(30.0), {TrackPanel::error}, 10.0, 12.0);
  const std::vector<double>& t = r.track.runs[0].t;
  ASSERT_FALSE(t.empty());
  EXPECT_LT(t.front(), 10.0) << "the curve reaches the left edge";
  EXPECT_GE(t.front(), 10.0 - 1e-3 - 1e-9);
  EXPECT_GE(t.back(), 12.0);
  EXPECT_LT(t.back(), 12.0 + 1e-3 + 1e-9) << "stops after the first step at or past the end";
  EXPECT_EQ(t.size(), 2002u);  // 9.999, 10.000, ..., 12.000 at dt = 1 ms
  for (std::size_t i = 1; i < t.size(); ++i) ASSERT_LE(t[i] - t[i - 1], 1e-3 + 1e-12) << i;
  EXPECT_EQ(r.status[0].state, RunState::running) << "the run goes no further than the window";
}

TEST(TrackRecording, RecordsOnlyTheColumnsThePanelsRead) {
  const SessionRecording err = record_one(case1(5.0), {TrackPanel::error}, 0.0, 5.0);
  EXPECT_EQ(err.track.runs[0].e.size(), err.track.runs[0].t.size());
  EXPECT_TRUE(err.track.runs[0].x.empty());
  EXPECT_TRUE(err.track.runs[0].F.empty());
  EXPECT_TRUE(err.track.runs[0].healthy_true.empty());
  const SessionRecording health = record_one(case1(5.0), {TrackPanel::healthy}, 0.0, 5.0);
  EXPECT_EQ(health.track.runs[0].healthy_true.size(), health.track.runs[0].t.size());
  EXPECT_EQ(health.track.runs[0].healthy_est.size(), health.track.runs[0].t.size());
  EXPECT_EQ(health.track.runs[0].healthy_true.front(), 16.0);
  EXPECT_TRUE(health.track.runs[0].e.empty());
  EXPECT_EQ(health.status[0].state, RunState::finished);
}

TEST(TrackRecording, AModeByPositionIsABandFromTheStepThatCrossedIntoIt) {
  Scenario sc = case1(120.0);
  sc.modes.resize(1);  // level track from t = 0, then the slope from 500 m
  ModeSpec slope = sc.modes[0];
  slope.theta_deg = 0.3;
  slope.at_position = 500.0;
  sc.modes.push_back(slope);
  ASSERT_TRUE(validate(sc).empty());
  // Only the error panel: the positions are recorded anyway, for the bands.
  const SessionRecording r = record_one(sc, {TrackPanel::error}, 0.0, 120.0);
  ASSERT_EQ(r.track.runs[0].x.size(), r.track.runs[0].t.size());
  std::vector<render::Interval> modes;
  for (const render::Interval& i : r.track.intervals)
    if (i.kind == render::Interval::Kind::mode) modes.push_back(i);
  ASSERT_EQ(modes.size(), 2u);
  // The engine lands a step on the crossing: the band starts at that step, where x = 500 m.
  Simulation sim(sc);
  double crossed = -1;
  while (!sim.done() && crossed < 0) {
    sim.step();
    for (const SimEvent& e : sim.take_events())
      if (e.kind == SimEvent::Kind::mode && e.id == 1) crossed = e.t;
  }
  ASSERT_GT(crossed, 0);
  EXPECT_DOUBLE_EQ(modes[0].t1, crossed);
  EXPECT_DOUBLE_EQ(modes[1].t0, crossed);
  EXPECT_EQ(modes[1].label, "M2: slope");
  EXPECT_DOUBLE_EQ(modes[1].t1, r.track.runs[0].t.back());
}

/// 6 km: 3 km level at 200 km/h, then 3 km of +10 per mille in a tunnel at 160 km/h; stops at
/// both ends.
Scenario short_line() {
  Scenario sc = case1(0.0);
  LineSpec line;
  line.name = "test line";
  line.sections = {{0, 3000, 0, 0, false, 200 / 3.6, ""}, {3000, 6000, 10, 0, true, 160 / 3.6, "tunnel"}};
  line.stations = {{"A", 0, 0}, {"B", 6000, 30}};
  line.base = sc.modes[0];
  sc.line = line;
  apply_line(sc, false);
  return sc;
}

TEST(TrackRecording, ALineRunCarriesItsProfileAndTheTrainIsWhereTheRunLeftIt) {
  const Scenario sc = short_line();
  ASSERT_TRUE(validate(sc).empty()) << validate(sc).front().message;
  const SessionRecording r = record_one(sc, {TrackPanel::error}, 0.0, 150.0);
  ASSERT_TRUE(r.track.profile.has_value());
  const render::LineProfile& p = *r.track.profile;
  ASSERT_EQ(p.sections.size(), 2u);
  EXPECT_EQ(p.sections[1].from_km, 3.0);
  EXPECT_TRUE(p.sections[1].tunnel);
  EXPECT_NEAR(p.sections[1].speed_limit_kmh, 160.0, 1e-12);
  ASSERT_EQ(p.stations.size(), 2u);
  EXPECT_EQ(p.stations[1].name, "B");
  ASSERT_EQ(r.track.runs[0].x.size(), r.track.runs[0].t.size()) << "the positions are recorded for the train's marker";

  // The figure of [0, 100] s puts the train where x was at 100 s, and the PNG draws it there.
  const render::Figure f = render::build_track_figure(r.track, {TrackPanel::error}, 0.0, 100.0);
  ASSERT_TRUE(f.profile.has_value());
  const auto at100 = std::upper_bound(r.track.runs[0].t.begin(), r.track.runs[0].t.end(), 100.0) - r.track.runs[0].t.begin() - 1;
  const double x100 = r.track.runs[0].x[static_cast<std::size_t>(at100)];
  EXPECT_GT(x100, 500.0) << "the train has moved";
  EXPECT_DOUBLE_EQ(f.profile->train_km, x100 * 1e-3);
  const auto renderer = render::make_renderer("osmesa");
  const render::RenderResult out = renderer->render(f, render::RenderOptions{});
  const render::test::Image img = render::test::decode_png(out.png);
  const render::Rgba train = render::theme_style(render::Theme::light).train;
  int lit = 0;
  const int col = static_cast<int>(out.layout.x_of_km(f.profile->train_km));
  for (int y = out.layout.profile.y0; y < out.layout.profile.y1; ++y) lit += img.at(col, y) == train;
  EXPECT_GT(lit, out.layout.profile.height() / 2);
}

// A plugin law's diagnostic channels: recorded with the run and drawn after the panels asked for,
// one panel each, the curve where its values are (t_seen is the instant the law was asked at, t:
// the diagonal of its panel).
TEST(TrackRecording, APluginLawsDiagnosticChannelsAreRecordedAndDrawnInPanelsOfTheirOwn) {
  Scenario sc = case1(30.0);
  sc.controller.kind = ControllerKind::plugin;
  sc.controller.plugin.library = PID_DIAGNOSTICS_PLUGIN;
  sc.controller.plugin.law = load_plugin_library(PID_DIAGNOSTICS_PLUGIN);
  const SessionRecording r = record_one(sc, {TrackPanel::error}, 10.0, 20.0);
  const render::RunTrack& run = r.track.runs[0];
  ASSERT_EQ(run.diagnostics.size(), 3u);
  EXPECT_EQ(run.diagnostics[0].name, "integral");
  EXPECT_EQ(run.diagnostics[1].name, "t_seen");
  EXPECT_EQ(run.diagnostics[2].name, "stage");
  ASSERT_EQ(run.diagnostics[1].v.size(), run.t.size());
  for (std::size_t k = 0; k < run.t.size(); ++k) ASSERT_EQ(run.diagnostics[1].v[k], run.t[k]) << k;

  const render::Figure f = render::build_track_figure(r.track, {TrackPanel::error}, 10.0, 20.0);
  ASSERT_EQ(f.panels.size(), 4u);
  EXPECT_EQ(f.panels[0].title, "position tracking error");
  EXPECT_EQ(f.panels[2].title, "diag_t_seen (the law's diagnostic channel)");
  EXPECT_EQ(f.panels[2].y_label, "t_seen");
  const auto renderer = render::make_renderer("osmesa");
  const render::RenderResult out = renderer->render(f, render::RenderOptions{});
  ASSERT_EQ(out.layout.panels.size(), 4u);
  const render::test::Image img = render::test::decode_png(out.png);
  const render::ThemeStyle& st = render::theme_style(render::Theme::light);
  const render::Rgba ink = st.palette[0];
  for (double t : {11.0, 13.0, 15.0, 17.0, 19.0}) {
    EXPECT_GE(render::test::max_alpha_near(img, out.layout.x_of(t), out.layout.y_of(2, t), ink, st.plot_background, 2), 0.8)
        << "the diagonal at t = " << t;
    EXPECT_LT(render::test::max_alpha_near(img, out.layout.x_of(t), out.layout.y_of(2, t < 15 ? t + 4 : t - 4), ink,
                                           st.plot_background, 2),
              0.5)
        << "off the diagonal at t = " << t;
  }
  // Without channels the same window is the one panel asked for.
  EXPECT_EQ(render::build_track_figure(record_one(case1(30.0), {TrackPanel::error}, 10.0, 20.0).track, {TrackPanel::error},
                                       10.0, 20.0)
                .panels.size(),
            1u);
}

TEST(TrackRecording, IntervalsHoldTheModesAndTheScheduledFaults) {
  Scenario sc = case1(50.0);
  FaultSpec f;
  f.motor = 3;
  f.from = 20.0;
  f.force = constant_signal(1e5);
  sc.schedule = {{20.0, Command{InjectFault{f}}}};
  ASSERT_TRUE(validate(sc).empty());
  const SessionRecording r = record_one(sc, {TrackPanel::healthy}, 0.0, 50.0);
  const auto& iv = r.track.intervals;
  const bool injected = std::any_of(iv.begin(), iv.end(), [](const render::Interval& i) {
    return i.kind == render::Interval::Kind::fault && i.t0 == 20.0 && i.label.find("motor 3") != std::string::npos;
  });
  EXPECT_TRUE(injected) << "a fault the schedule injected is drawn";
  EXPECT_TRUE(std::any_of(iv.begin(), iv.end(), [](const render::Interval& i) { return i.kind == render::Interval::Kind::mode; }));
  EXPECT_EQ(r.track.title, "paper-case1");
  EXPECT_EQ(r.track.runs[0].healthy_true.back(), 15.0);
}

TEST(TrackRecording, ADivergedRunIsRecordedUpToThereAndMarked) {
  Scenario sc = case1(100.0);
  sc.limits.max_abs_e = 0.1;  // exceeded at once: the initial offset is 0.55 m
  const SessionRecording r = record_one(sc, {TrackPanel::error}, 0.0, 100.0);
  EXPECT_EQ(r.status[0].state, RunState::diverged);
  ASSERT_FALSE(r.track.runs[0].t.empty());
  EXPECT_LE(r.track.runs[0].t.back(), r.status[0].t);
  const auto& iv = r.track.intervals;
  EXPECT_TRUE(std::any_of(iv.begin(), iv.end(), [&](const render::Interval& i) { return i.label == "diverged" && i.t0 == r.status[0].t; }));
}

/// paper-case1 for 20 s with adaptive, pid and fixed_gain side by side, as a scenario file has it.
std::vector<runtime::CompareRun> three_controllers() {
  nlohmann::json j = codec::scenario_source_json("paper-case1");
  j["duration"] = 20;
  j["compare"] = {"adaptive", "pid", "fixed_gain"};
  std::vector<runtime::CompareRun> runs;
  auto compared = codec::compared_runs_from_json(j);  // kept: the loop must not range over a temporary's inside
  for (codec::ComparedRun& r : compared.value()) runs.push_back({r.name, std::move(r.scenario)});
  return runs;
}

TEST(TrackRecording, AComparisonRecordsEachRunAsItRunsAlone) {
  const std::vector<runtime::CompareRun> runs = three_controllers();
  ASSERT_EQ(runs.size(), 3u);
  const SessionRecording rec = record_session(runs, {TrackPanel::distance, TrackPanel::error, TrackPanel::force}, 5.0, 15.0);
  const std::vector<render::RunTrack>& tracks = rec.track.runs;
  ASSERT_EQ(tracks.size(), 3u);
  EXPECT_EQ(tracks[0].name, "adaptive");
  EXPECT_EQ(tracks[1].name, "pid");
  EXPECT_EQ(tracks[2].name, "fixed_gain");
  ASSERT_EQ(rec.status.size(), 3u);
  EXPECT_FALSE(tracks[0].x.empty()) << "run 0 records the distance panel";
  EXPECT_TRUE(tracks[1].x.empty()) << "the others record only what every run draws";
  EXPECT_TRUE(tracks[1].ev.empty()) << "the speed_error panel is not drawn";
  // Each run's error and force at every recorded step are those of the run by itself, as
  // `hstsim run --every-steps 1` writes them (run_headless_rows), bit for bit.
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::map<double, std::pair<double, double>> alone;
    runtime::run_headless_rows(
        runs[k].scenario,
        [&](const LightSample& row, const Simulation&) {
          alone[row.c[LightSample::t]] = {row.c[LightSample::e], row.c[LightSample::F]};
        },
        {1, 15.0 + 1e-3});
    const render::RunTrack& r = tracks[k];
    ASSERT_EQ(r.t.size(), 10002u) << runs[k].name;  // 4.999 .. 15.000 at 1 ms
    ASSERT_EQ(r.e.size(), r.t.size());
    ASSERT_EQ(r.F.size(), r.t.size());
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      const auto it = alone.find(r.t[i]);
      ASSERT_NE(it, alone.end()) << runs[k].name << ": t = " << r.t[i] << " is not a step of the run alone";
      ASSERT_EQ(r.e[i], it->second.first) << runs[k].name << " at t = " << r.t[i];
      ASSERT_EQ(r.F[i], it->second.second) << runs[k].name << " at t = " << r.t[i];
    }
  }
  // The controllers really differ.
  EXPECT_NE(tracks[0].e.back(), tracks[1].e.back());
  EXPECT_NE(tracks[1].e.back(), tracks[2].e.back());
}

TEST(TrackRecording, AComparisonWithoutAPanelThatDrawsEveryRunRecordsOnlyTheFirst) {
  const SessionRecording rec = record_session(three_controllers(), {TrackPanel::distance}, 0.0, 5.0);
  ASSERT_EQ(rec.track.runs.size(), 1u);
  EXPECT_EQ(rec.track.runs[0].name, "adaptive");
  EXPECT_EQ(rec.status.size(), 1u);
  EXPECT_THROW(record_session({}, {TrackPanel::error}, 0.0, 5.0), std::invalid_argument);
}

TEST(TrackRecording, ASingleRunAndAComparisonOfOneAreTheSameRecording) {
  const std::vector<runtime::CompareRun> runs = three_controllers();
  const SessionRecording one = record_one(runs[0].scenario, {TrackPanel::error, TrackPanel::force}, 2.0, 4.0);
  const SessionRecording first = record_session({runs[0]}, {TrackPanel::error, TrackPanel::force}, 2.0, 4.0);
  ASSERT_EQ(first.track.runs.size(), 1u);
  EXPECT_EQ(first.track.runs[0].name, "adaptive");
  EXPECT_EQ(one.track.runs[0].name, "");
  EXPECT_EQ(one.track.runs[0].t, first.track.runs[0].t);
  EXPECT_EQ(one.track.runs[0].e, first.track.runs[0].e);
  EXPECT_EQ(one.track.runs[0].F, first.track.runs[0].F);
  EXPECT_EQ(one.track.title, first.track.title);
  EXPECT_EQ(one.track.intervals.size(), first.track.intervals.size());
}

TEST(TrackRecording, ADivergedComparedRunIsNamedWithItsTime) {
  std::vector<runtime::CompareRun> runs = three_controllers();
  runs[1].scenario.limits.max_abs_e = 0.1;  // pid: exceeded at once (the initial offset is 0.55 m)
  const SessionRecording rec = record_session(runs, {TrackPanel::error}, 0.0, 20.0);
  EXPECT_EQ(rec.status[1].state, RunState::diverged);
  const render::RunTrack& pid = rec.track.runs[1];
  EXPECT_EQ(pid.diverged_at, rec.status[1].t);
  EXPECT_LE(pid.t.back(), rec.status[1].t);
  EXPECT_TRUE(std::isnan(rec.track.runs[0].diverged_at));
  const render::Figure f = render::build_track_figure(rec.track, {TrackPanel::error}, 0.0, 20.0);
  ASSERT_EQ(f.legend.size(), 3u);
  EXPECT_EQ(f.legend[1].label.rfind("pid (diverged at ", 0), 0u) << f.legend[1].label;
}

}  // namespace
}  // namespace hstsim::snapshot
