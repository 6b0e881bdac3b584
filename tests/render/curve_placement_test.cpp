// The curves land where the axes say: every value is checked against the layout's own
// data-to-pixel mapping, within one pixel, on the decoded PNG.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render_fixture.hpp"
#include "server/render/theme_style.hpp"

namespace hstsim::render::test {
namespace {

constexpr double kInk = 0.7;    // a curve pixel: at least 70 % of the curve's colour
constexpr double kClear = 0.3;  // background: at most 30 %

class CurvePlacement : public ::testing::Test {
 protected:
  void SetUp() override {
    fig_ = sine_step_spike();
    const RenderResult r = shared_renderer().render(fig_, RenderOptions{});
    img_ = decode_png(r.png);
    L_ = r.layout;
    ink_ = theme_style(Theme::light).palette[0];
    paper_ = theme_style(Theme::light).plot_background;
  }
  /// The time at the centre of pixel column x.
  double t_at(int x) const {
    const PixelRect& p = L_.panels[0].plot;
    return L_.t0 + (x + 0.5 - p.x0) / p.width() * (L_.t1 - L_.t0);
  }
  double alpha(int x, int y) const { return blend_alpha(img_.at(x, y), ink_, paper_); }

  Figure fig_;
  Image img_;
  FigureLayout L_;
  Rgba ink_, paper_;
};

TEST_F(CurvePlacement, SineIsWhereTheAxesPutIt) {
  const PanelLayout& pl = L_.panels[0];
  EXPECT_DOUBLE_EQ(pl.y_min, -1.25);  // the fixed range is used as given
  EXPECT_DOUBLE_EQ(pl.y_max, 1.25);
  const double col = (L_.t1 - L_.t0) / pl.plot.width();
  int checked = 0;
  for (int x = pl.plot.x0 + 2; x < pl.plot.x1 - 2; ++x) {
    const double t = t_at(x);
    const double y = L_.y_of(0, sine_value(t));
    ASSERT_GE(max_alpha_near(img_, x + 0.5, y, ink_, paper_, 1), kInk) << "no curve within 1 px of t = " << t << " s";
    // Nothing of the curve away from it: beyond 3 px of the span the column's samples cover.
    double lo = 1e9, hi = -1e9;
    for (double tt = t - col; tt <= t + col; tt += col / 8) {
      lo = std::min(lo, L_.y_of(0, sine_value(tt)));
      hi = std::max(hi, L_.y_of(0, sine_value(tt)));
    }
    for (int yy = pl.plot.y0; yy < pl.plot.y1; ++yy)
      if (yy < lo - 3 || yy > hi + 3) {
        ASSERT_LT(alpha(x, yy), kClear) << "stray ink at x " << x << ", y " << yy;
      }
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST_F(CurvePlacement, StepIsFlatThenRisesAtItsTime) {
  const PanelLayout& pl = L_.panels[1];
  // Auto range: round limits around [0, 1] with room, ticks at round values.
  EXPECT_LT(pl.y_min, 0.0);
  EXPECT_GT(pl.y_max, 1.0);
  EXPECT_GT(pl.y_min, -0.2);
  EXPECT_LT(pl.y_max, 1.2);
  const int x_step = static_cast<int>(std::floor(L_.x_of(kStepTime)));
  for (int x = pl.plot.x0 + 2; x < pl.plot.x1 - 2; ++x) {
    if (std::abs(x - x_step) <= 2) continue;
    const double v = t_at(x) < kStepTime ? 0.0 : 1.0;
    ASSERT_GE(max_alpha_near(img_, x + 0.5, L_.y_of(1, v), ink_, paper_, 1), kInk) << "x " << x;
    ASSERT_LT(alpha(x, static_cast<int>(L_.y_of(1, 1.0 - v))), kClear) << "x " << x;
  }
  // The riser covers the whole height at the step's column.
  for (double v = 0.1; v < 0.95; v += 0.1)
    ASSERT_GE(max_alpha_near(img_, L_.x_of(kStepTime), L_.y_of(1, v), ink_, paper_, 1), kInk) << "v " << v;
  for (double v = 0.1; v < 0.95; v += 0.1) {
    EXPECT_LT(alpha(x_step - 4, static_cast<int>(L_.y_of(1, v))), kClear);
    EXPECT_LT(alpha(x_step + 4, static_cast<int>(L_.y_of(1, v))), kClear);
  }
}

TEST_F(CurvePlacement, OneSampleSpikeSurvivesDecimation) {
  const PanelLayout& pl = L_.panels[2];
  ASSERT_EQ(fig_.panels[2].series[0].t.size(), 2'000'001u);
  EXPECT_GT(pl.y_max, 1.0);  // the auto range saw the spike
  const double xs = L_.x_of(kSpikeTime);
  for (double v : {0.25, 0.5, 0.75, 1.0})
    ASSERT_GE(max_alpha_near(img_, xs, L_.y_of(2, v), ink_, paper_, 1), kInk) << "spike missing at " << v;
  // A single sample is a single stroke: a few pixels away it is background again.
  for (int dx : {-5, 5}) EXPECT_LT(alpha(static_cast<int>(xs) + dx, static_cast<int>(L_.y_of(2, 0.5))), kClear);
  // And the zeros elsewhere stay on the zero line.
  for (int x = pl.plot.x0 + 2; x < pl.plot.x1 - 2; x += 7)
    if (std::abs(x - xs) > 3) {
      ASSERT_GE(max_alpha_near(img_, x + 0.5, L_.y_of(2, 0.0), ink_, paper_, 1), kInk) << x;
    }
}

TEST_F(CurvePlacement, PanelsShareTheTimeAxisAndStack) {
  ASSERT_EQ(L_.panels.size(), 3u);
  for (std::size_t p = 1; p < L_.panels.size(); ++p) {
    EXPECT_EQ(L_.panels[p].plot.x0, L_.panels[0].plot.x0);
    EXPECT_EQ(L_.panels[p].plot.x1, L_.panels[0].plot.x1);
    EXPECT_GT(L_.panels[p].plot.y0, L_.panels[p - 1].plot.y1);
  }
  EXPECT_DOUBLE_EQ(L_.x_of(L_.t0), L_.panels[0].plot.x0);
  EXPECT_DOUBLE_EQ(L_.x_of(L_.t1), L_.panels[0].plot.x1);
  for (std::size_t p = 0; p < L_.panels.size(); ++p) {
    const int pi = static_cast<int>(p);
    EXPECT_DOUBLE_EQ(L_.y_of(pi, L_.panels[p].y_min), L_.panels[p].plot.y1);
    EXPECT_DOUBLE_EQ(L_.y_of(pi, L_.panels[p].y_max), L_.panels[p].plot.y0);
  }
}

TEST(CurvePlacementPrint, PrintThemeIsGreyscale) {
  // The golden figure: it has every kind of mark (bands, hatching, strips, an instant, dashes).
  const Image img = decode_png(shared_renderer().render_png(golden_figure(), RenderOptions{1280, 720, Theme::print}));
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgba c = img.at(x, y);
      ASSERT_TRUE(c.r == c.g && c.g == c.b) << "colour at " << x << "," << y;
    }
}

}  // namespace
}  // namespace hstsim::render::test
