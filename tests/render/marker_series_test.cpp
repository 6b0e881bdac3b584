// Scatter series (Series::markers): a dot at every point where the axes put it, nothing between
// the dots, and at most one dot per pixel however many points there are.

#include <gtest/gtest.h>

#include <cmath>

#include "render_fixture.hpp"
#include "server/render/draw_list.hpp"
#include "server/render/figure_painter.hpp"
#include "server/render/font_atlas.hpp"
#include "server/render/theme_style.hpp"

namespace hstsim::render::test {
namespace {

/// Ten points on a fixed range, far enough apart to tell each dot from the next.
Figure ten_points() {
  Figure f;
  f.title = "scatter";
  f.x_label = "x [-]";
  f.t0 = 0.0;
  f.t1 = 10.0;
  Panel p;
  p.title = "points";
  p.y_label = "y [-]";
  p.y_min = 0.0;
  p.y_max = 100.0;
  Series s;
  s.label = "points";
  s.color = 0;
  s.markers = true;
  for (int i = 0; i < 10; ++i) {
    s.t.push_back(0.5 + i);
    s.v.push_back(i % 2 ? 80.0 - 3 * i : 10.0 + 5 * i);
  }
  p.series.push_back(std::move(s));
  f.panels.push_back(std::move(p));
  return f;
}

TEST(MarkerSeries, EachPointIsADotWhereTheAxesPutItAndNothingJoinsThem) {
  const Figure f = ten_points();
  const RenderResult r = shared_renderer().render(f, RenderOptions{});
  const Image img = decode_png(r.png);
  const FigureLayout& L = r.layout;
  const Rgba ink = theme_style(Theme::light).palette[0];
  const Rgba paper = theme_style(Theme::light).plot_background;
  const Series& s = f.panels[0].series[0];
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    const double x = L.x_of(s.t[i]), y = L.y_of(0, s.v[i]);
    EXPECT_GE(max_alpha_near(img, x, y, ink, paper, 1), 0.9) << "no dot at point " << i;
    // A third of the way to the next point (a line would be there; halfway is a grid line), the
    // plot is clear.
    if (i + 1 < s.t.size()) {
      const double mx = x + (L.x_of(s.t[i + 1]) - x) / 3, my = y + (L.y_of(0, s.v[i + 1]) - y) / 3;
      EXPECT_LT(max_alpha_near(img, mx, my, ink, paper, 2), 0.1) << "ink between points " << i << " and " << i + 1;
    }
  }
}

TEST(MarkerSeries, AMillionPointsCostAtMostOneDotPerPixel) {
  Figure f = ten_points();
  Series& s = f.panels[0].series[0];
  s.t.clear();
  s.v.clear();
  for (int i = 0; i < 1'000'000; ++i) {
    s.t.push_back(10.0 * i / 1e6);
    s.v.push_back(50.0 + 40.0 * std::sin(i * 2e-6));  // a smooth curve: a few pixels per column
  }
  FontAtlas fonts = FontAtlas::dejavu();
  const RenderOptions o{320, 200, Theme::light};
  const FigureLayout L = layout_figure(f, o, fonts);
  DrawList out;
  paint_figure(f, L, theme_style(Theme::light), fonts, out);
  std::size_t stroke_vertices = 0;
  for (const DrawBatch& b : out.batches())
    if (b.primitive == Primitive::stroke) stroke_vertices += b.count;
  const std::size_t pixels = static_cast<std::size_t>(L.panels[0].plot.width()) * L.panels[0].plot.height();
  EXPECT_GT(stroke_vertices, 0u);
  EXPECT_LE(stroke_vertices, 6 * pixels) << "more dots than pixels";
  EXPECT_LT(stroke_vertices, 6 * 5'000u);  // the curve lights a few pixels per column, not a million
}

}  // namespace
}  // namespace hstsim::render::test
