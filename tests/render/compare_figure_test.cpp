// Compared runs in one track plot (a comparison's runs side by side): every run's curve in the
// error, speed-error and force panels in its own colour, where its values put it on the decoded
// PNG, and the legend under the title naming the runs with swatches of those colours. With one
// run the figure is the single run's.

#include <gtest/gtest.h>

#include <cmath>

#include "render_fixture.hpp"
#include "server/render/theme_style.hpp"
#include "server/render/track_figure.hpp"

namespace hstsim::render::test {
namespace {

/// Three runs over [0, 100] s with constant, distinct values: run 0 ("adaptive") at 0.1 m,
/// 0.01 m/s, 110 kN; "pid" at -0.2, -0.02, -45; "fixed_gain" at 0.3, 0.03, 190, diverged at 60 s
/// (so its curves end there).
SessionTrack three_runs() {
  SessionTrack s;
  s.title = "comparison";
  s.runs.resize(3);
  RunTrack& c = s.runs[0];
  const TrackColumnSet all = track_panel_columns(
      {TrackPanel::distance, TrackPanel::error, TrackPanel::speed_error, TrackPanel::force, TrackPanel::healthy});
  for (int i = 0; i <= 1000; ++i) {
    StepPoint p;
    p.t = i * 0.1;
    p.x = 80.0 * p.t;
    p.xm = p.x + 0.1;
    p.e = 0.1;
    p.ev = 0.01;
    p.F = 110e3;
    p.nu0 = 25e3;
    c.append(p, all, 4.0, 4.0);
  }
  c.name = "adaptive";
  RunTrack& pid = s.runs[1];
  RunTrack& fixed = s.runs[2];
  pid.name = "pid";
  fixed.name = "fixed_gain";
  fixed.diverged_at = 60.0;
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 0.1;
    pid.t.push_back(t);
    pid.e.push_back(-0.2);
    pid.ev.push_back(-0.02);
    pid.F.push_back(-45e3);
    if (t > 60.0) continue;
    fixed.t.push_back(t);
    fixed.e.push_back(0.3);
    fixed.ev.push_back(0.03);
    fixed.F.push_back(190e3);
  }
  return s;
}

const std::vector<TrackPanel> kPanels = {TrackPanel::distance, TrackPanel::error, TrackPanel::speed_error,
                                         TrackPanel::force};

TEST(CompareFigure, EveryRunIsASeriesOfItsOwnColourInTheComparedPanelsAndTheLegendNamesThem) {
  const Figure f = build_track_figure(three_runs(), kPanels, 0.0, 100.0);
  ASSERT_EQ(f.legend.size(), 3u);
  EXPECT_EQ(f.legend[0].label, "adaptive");
  EXPECT_EQ(f.legend[1].label, "pid");
  EXPECT_EQ(f.legend[2].label, "fixed_gain (diverged at 60.0 s)");
  ASSERT_EQ(f.panels.size(), 4u);
  EXPECT_EQ(f.panels[0].title, "position (adaptive)");
  ASSERT_EQ(f.panels[0].series.size(), 2u) << "x and xm of run 0 only";
  for (std::size_t p = 1; p < 4; ++p) {
    const Panel& panel = f.panels[p];
    ASSERT_EQ(panel.series.size(), 3u) << panel.title << ": one series per run (the force panel without ν₀)";
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(panel.series[k].color, f.legend[k].color) << panel.title << " run " << k;
      EXPECT_TRUE(panel.series[k].label.empty()) << "the figure's legend names the runs, not each panel";
    }
  }
  EXPECT_EQ(f.legend[0].color, 0) << "run 0 keeps a single run's colour";
  EXPECT_NE(f.legend[1].color, 1) << "colour 1 is the reference's";
  EXPECT_NE(f.legend[2].color, f.legend[1].color);
  EXPECT_DOUBLE_EQ(f.panels[3].series[1].v.front(), -45.0);  // kN
  EXPECT_LE(f.panels[1].series[2].t.back(), 60.1) << "the diverged run ends where its recording does";
}

TEST(CompareFigure, WithOneRunTheFigureIsTheSingleRunsOne) {
  SessionTrack c = three_runs();
  c.runs.resize(1);
  const Figure f = build_track_figure(c, kPanels, 0.0, 100.0);
  EXPECT_TRUE(f.legend.empty());
  EXPECT_EQ(f.panels[0].title, "position");
  ASSERT_EQ(f.panels[1].series.size(), 1u);
  EXPECT_EQ(f.panels[1].series[0].label, "e = x − xₘ");
  ASSERT_EQ(f.panels[3].series.size(), 2u);
  EXPECT_EQ(f.panels[3].series[1].label, "ν₀ (command per motor)");
  const RenderResult r = shared_renderer().render(f, RenderOptions{});
  EXPECT_TRUE(r.layout.legend.empty());
  EXPECT_TRUE(r.layout.legend_swatches.empty());
}

TEST(CompareFigure, PanelsThatDrawOnlyRunZeroNameNoRuns) {
  const Figure f = build_track_figure(three_runs(), {TrackPanel::distance, TrackPanel::healthy}, 0.0, 100.0);
  EXPECT_TRUE(f.legend.empty()) << "no legend naming runs that are not drawn";
  EXPECT_EQ(f.panels[0].title, "position");
  EXPECT_EQ(f.panels[1].title, "healthy motors");
}

TEST(CompareFigure, EachRunsColourIsWhereItsValuesPutItAndTheLegendSwatchesHaveThem) {
  const SessionTrack c = three_runs();
  const Figure f = build_track_figure(c, kPanels, 0.0, 100.0);
  const RenderResult r = shared_renderer().render(f, RenderOptions{});
  const Image img = decode_png(r.png);
  const FigureLayout& L = r.layout;
  const ThemeStyle& st = theme_style(Theme::light);
  auto ink = [&](std::size_t run) { return st.palette[static_cast<std::size_t>(f.legend[run].color)]; };

  // The legend's row is between the title and the first strip/panel.
  ASSERT_FALSE(L.legend.empty());
  EXPECT_GE(L.legend.y0, L.title.y1);
  EXPECT_LT(L.legend.y1, L.panels.front().header.y0);
  ASSERT_EQ(L.legend_swatches.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const PixelRect& sw = L.legend_swatches[k];
    EXPECT_TRUE(L.legend.contains(sw.x0, sw.y0)) << "swatch " << k;
    const double cx = (sw.x0 + sw.x1) * 0.5, cy = (sw.y0 + sw.y1) * 0.5;
    EXPECT_GE(max_alpha_near(img, cx, cy, ink(k), st.background, 1), 0.8) << "legend swatch " << k;
    for (std::size_t j = 0; j < 3; ++j)
      if (f.legend[j].color != f.legend[k].color) {
        EXPECT_LT(max_alpha_near(img, cx, cy, ink(j), st.background, 1), 0.5) << "swatch " << k << " in colour " << j;
      }
    if (k > 0) {
      EXPECT_GT(sw.x0, L.legend_label_x[k - 1]) << "entries side by side";
    }
  }

  // Panels 1..3 (error, speed error, force): each run's constant value in its colour at two
  // times; the diverged run only before 60 s.
  const double values[3][3] = {{0.1, -0.2, 0.3}, {0.01, -0.02, 0.03}, {110.0, -45.0, 190.0}};
  for (int p = 1; p <= 3; ++p)
    for (std::size_t k = 0; k < 3; ++k) {
      const double y = L.y_of(p, values[p - 1][k]);
      for (double t : {33.0, 87.0}) {  // off the grid lines
        const double a = max_alpha_near(img, L.x_of(t), y, ink(k), st.plot_background, 1);
        if (k == 2 && t > 60.0)
          EXPECT_LT(a, 0.1) << f.panels[p].title << ": fixed_gain after it diverged";
        else
          EXPECT_GE(a, 0.8) << f.panels[p].title << ": run " << k << " at t = " << t;
      }
      // Not at another run's value.
      const double other = L.y_of(p, values[p - 1][(k + 1) % 3]);
      EXPECT_LT(max_alpha_near(img, L.x_of(33.0), other, ink(k), st.plot_background, 0), 0.1)
          << f.panels[p].title << ": run " << k << " at run " << (k + 1) % 3 << "'s value";
    }
}

TEST(CompareFigure, ALegendEntryWithoutAColourIsRefused) {
  Figure f = build_track_figure(three_runs(), kPanels, 0.0, 100.0);
  f.legend[1].color = -1;
  try {
    shared_renderer().render_png(f, RenderOptions{});
    FAIL() << "rendered a legend entry without a colour";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("legend entry 1 (pid)"), std::string::npos) << e.what();
  }
}

TEST(CompareFigure, CompactImagesDrawTheRunsWithoutTheLegendRow) {
  const Figure f = build_track_figure(three_runs(), kPanels, 0.0, 100.0);
  const RenderResult r = shared_renderer().render(f, RenderOptions{200, 150, Theme::light});
  EXPECT_TRUE(r.layout.compact);
  EXPECT_TRUE(r.layout.legend.empty());
  EXPECT_TRUE(r.layout.legend_swatches.empty());
}

}  // namespace
}  // namespace hstsim::render::test
