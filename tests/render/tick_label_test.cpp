// Tick labels are drawn: glyph pixels in the label bands, one cluster of them per x tick,
// centred on its tick; ticks sit at round 1-2-5 values.

#include <gtest/gtest.h>

#include <cmath>

#include "render_fixture.hpp"
#include "server/render/font_atlas.hpp"

namespace hstsim::render::test {
namespace {

bool is_ink(Rgba c) { return (c.r + c.g + c.b) / 3 < 150; }  // text is dark grey on white

int ink_in(const Image& img, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) n += is_ink(img.at(x, y));
  return n;
}

class TickLabels : public ::testing::Test {
 protected:
  void SetUp() override {
    const RenderResult r = shared_renderer().render(sine_step_spike(), RenderOptions{});
    img_ = decode_png(r.png);
    L_ = r.layout;
  }
  Image img_;
  FigureLayout L_;
};

TEST_F(TickLabels, TimeTicksAreRoundAndEachHasItsLabelUnderIt) {
  // 2000 s over about 1200 px: steps of 200 s (a 2 x 10^n step).
  ASSERT_GE(L_.x_ticks.values.size(), 5u);
  EXPECT_DOUBLE_EQ(L_.x_ticks.step, 200.0);
  EXPECT_EQ(L_.x_ticks.labels.front(), "0");
  EXPECT_EQ(L_.x_ticks.labels.back(), "2000");

  // Columns with ink in the label band, grouped into clusters separated by > 3 blank columns.
  FontAtlas fonts = FontAtlas::dejavu();
  const FontMetrics m = fonts.metrics(FontFace::regular, L_.tick_px);
  const int y0 = L_.x_labels_baseline - m.ascent, y1 = L_.x_labels_baseline + m.descent;
  std::vector<std::pair<int, int>> clusters;
  int blank = 1000;
  for (int x = 0; x < img_.width; ++x) {
    const bool ink = ink_in(img_, x, y0, x + 1, y1) > 0;
    if (ink && blank > 3) clusters.push_back({x, x});
    if (ink) clusters.back().second = x, blank = 0;
    else ++blank;
  }
  ASSERT_EQ(clusters.size(), L_.x_ticks.values.size());
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    const double centre = 0.5 * (clusters[i].first + clusters[i].second + 1);
    const double tick = L_.x_of(L_.x_ticks.values[i]);
    const int w = fonts.text_width(FontFace::regular, L_.tick_px, L_.x_ticks.labels[i]);
    const bool clamped = tick - w / 2.0 < 1 || tick + w / 2.0 > img_.width - 1;
    if (!clamped) {
      EXPECT_NEAR(centre, tick, 2.0) << "label " << L_.x_ticks.labels[i];
    }
    EXPECT_NEAR(clusters[i].second - clusters[i].first + 1, w, 3) << "label " << L_.x_ticks.labels[i];
  }
}

TEST_F(TickLabels, EveryValueTickHasGlyphsLeftOfTheAxisAndNothingBetween) {
  FontAtlas fonts = FontAtlas::dejavu();
  const FontMetrics m = fonts.metrics(FontFace::regular, L_.tick_px);
  for (std::size_t p = 0; p < L_.panels.size(); ++p) {
    const PanelLayout& pl = L_.panels[p];
    ASSERT_GE(pl.y_ticks.values.size(), 2u) << "panel " << p;
    const int right = pl.plot.x0 - L_.tick_len - 1;
    for (std::size_t i = 0; i < pl.y_ticks.values.size(); ++i) {
      const int y = static_cast<int>(L_.y_of(static_cast<int>(p), pl.y_ticks.values[i]));
      const int w = fonts.text_width(FontFace::regular, L_.tick_px, pl.y_ticks.labels[i]);
      EXPECT_GT(ink_in(img_, right - w - L_.gap - 2, y - m.ascent, right, y + m.ascent), 10)
          << "panel " << p << " label " << pl.y_ticks.labels[i];
      // Halfway to the next tick, when there is room for a blank row, the band is empty.
      if (i + 1 < pl.y_ticks.values.size()) {
        const int y_next = static_cast<int>(L_.y_of(static_cast<int>(p), pl.y_ticks.values[i + 1]));
        if (y - y_next > 2 * m.line_height) {
          const int mid = (y + y_next) / 2;
          EXPECT_EQ(ink_in(img_, right - w - 2, mid - 2, right, mid + 2), 0) << "panel " << p;
        }
      }
    }
  }
}

TEST_F(TickLabels, TitlesAndAxisTitlesAreDrawn) {
  EXPECT_GT(ink_in(img_, L_.title.x0, L_.title.y0, L_.title.x1, L_.title.y1), 100);
  for (const PanelLayout& pl : L_.panels) {
    EXPECT_GT(ink_in(img_, pl.header.x0, pl.header.y0, pl.header.x0 + 150, pl.header.y1), 50);  // panel title
    EXPECT_GT(ink_in(img_, L_.y_title_x, pl.plot.y0, L_.y_title_x + L_.label_px + 2, pl.plot.y1), 30);  // rotated y title
  }
  EXPECT_GT(ink_in(img_, L_.panels[0].plot.x0, L_.x_title_baseline - L_.label_px, L_.panels[0].plot.x1, L_.x_title_baseline + 4), 30);
}

}  // namespace
}  // namespace hstsim::render::test
