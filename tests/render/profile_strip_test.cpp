// The line profile strip (Figure::profile): tunnels, the elevation, the speed limit, stations and
// the train where the layout's km axis puts them, on the decoded PNG; and a figure without a
// profile laid out exactly as before.

#include <gtest/gtest.h>

#include <cmath>

#include "render_fixture.hpp"
#include "server/render/theme_style.hpp"

namespace hstsim::render::test {
namespace {

/// One panel over [0, 100] s and a 30 km line: 10 km level at 300 km/h, 10 km of +12 per mille
/// in a tunnel at 250 km/h, 10 km of -8 per mille at 300 km/h; stations at 0 and 30 km, the
/// train at 17.5 km.
Figure with_profile() {
  Figure f;
  f.title = "line";
  f.t0 = 0.0;
  f.t1 = 100.0;
  Panel p;
  p.title = "flat";
  p.y_label = "y [-]";
  p.y_min = -1;
  p.y_max = 1;
  p.series.push_back(Series{"zero", {0.0, 100.0}, {0.0, 0.0}, 0, false});
  f.panels.push_back(std::move(p));
  LineProfile lp;
  lp.sections = {{0, 10, 0, false, 300}, {10, 20, 12, true, 250}, {20, 30, -8, false, 300}};
  lp.stations = {{0, "Ahlen"}, {30, "Bergheim"}};
  lp.train_km = 17.5;
  f.profile = lp;
  return f;
}

TEST(ProfileStrip, ElevationIsTheGradientIntegratedAlongTheLine) {
  const std::vector<double> z = profile_elevations(*with_profile().profile);
  ASSERT_EQ(z.size(), 4u);
  EXPECT_DOUBLE_EQ(z[0], 0.0);
  EXPECT_DOUBLE_EQ(z[1], 0.0);
  EXPECT_NEAR(z[2], 120.0, 1e-9);  // 10 km at 12 per mille
  EXPECT_NEAR(z[3], 40.0, 1e-9);   // then 10 km at -8
}

TEST(ProfileStrip, EveryPartIsWhereTheKmAxisPutsIt) {
  const Figure f = with_profile();
  const RenderResult r = shared_renderer().render(f, RenderOptions{});
  const Image img = decode_png(r.png);
  const FigureLayout& L = r.layout;
  const ThemeStyle& st = theme_style(Theme::light);
  ASSERT_FALSE(L.profile.empty());
  EXPECT_GT(L.profile.y0, L.panels.back().plot.y1) << "the strip is under the time axis";
  EXPECT_LE(L.km_title_baseline, L.height);
  EXPECT_EQ(L.km0, 0.0);
  EXPECT_EQ(L.km1, 30.0);

  // The tunnel: its colour in a column inside it, away from the curves, and not outside it.
  auto count_in_column = [&](double x, Rgba c) {
    int n = 0;
    for (int y = L.profile.y0; y < L.profile.y1; ++y) n += img.at(static_cast<int>(x), y) == c;
    return n;
  };
  EXPECT_GT(count_in_column(L.x_of_km(12.5), st.tunnel), L.profile.height() / 2);
  EXPECT_EQ(count_in_column(L.x_of_km(5.0), st.tunnel), 0);
  EXPECT_EQ(count_in_column(L.x_of_km(25.0), st.tunnel), 0);

  // The speed limit: 300 km/h over the first section, 250 in the tunnel (over its shading).
  EXPECT_GE(max_alpha_near(img, L.x_of_km(5.0), L.y_of_speed(300), st.speed_limit, st.plot_background, 1), 0.8);
  EXPECT_GE(max_alpha_near(img, L.x_of_km(14.0), L.y_of_speed(250), st.speed_limit, st.tunnel, 1), 0.8);
  EXPECT_LT(max_alpha_near(img, L.x_of_km(5.0), L.y_of_speed(250), st.speed_limit, st.plot_background, 1), 0.1);

  // The elevation: level, then rising at 12 per mille (60 m at 15 km), then falling.
  EXPECT_GE(max_alpha_near(img, L.x_of_km(5.0), L.y_of_elevation(0), st.elevation, st.plot_background, 1), 0.8);
  EXPECT_GE(max_alpha_near(img, L.x_of_km(15.0), L.y_of_elevation(60), st.elevation, st.tunnel, 1), 0.8);
  EXPECT_GE(max_alpha_near(img, L.x_of_km(25.0), L.y_of_elevation(80), st.elevation, st.plot_background, 1), 0.8);

  // The train: a bold line at 17.5 km over the strip's height.
  const double xt = L.x_of_km(17.5);
  EXPECT_GT(count_in_column(xt, st.train), L.profile.height() * 3 / 4);
  EXPECT_EQ(count_in_column(L.x_of_km(12.5), st.train), 0);
}

TEST(ProfileStrip, AFigureWithoutOneIsLaidOutAsBefore) {
  Figure f = with_profile();
  f.profile.reset();
  const RenderResult r = shared_renderer().render(f, RenderOptions{});
  EXPECT_TRUE(r.layout.profile.empty());
  const RenderResult with = shared_renderer().render(with_profile(), RenderOptions{});
  EXPECT_LT(with.layout.panels.back().plot.y1, r.layout.panels.back().plot.y1) << "the strip takes its room from the panels";
  EXPECT_EQ(with.layout.panels.front().plot.y0, r.layout.panels.front().plot.y0);
}

TEST(ProfileStrip, ABadProfileIsRefusedNamingTheSection) {
  Figure f = with_profile();
  f.profile->sections[1].from_km = 11;
  try {
    shared_renderer().render_png(f, RenderOptions{});
    FAIL() << "rendered a line with a gap";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("line profile section 1 does not start where the one before ends"), std::string::npos)
        << e.what();
  }
  f.profile->sections.clear();
  EXPECT_THROW(shared_renderer().render_png(f, RenderOptions{}), RenderError);
}

TEST(ProfileStrip, SmallImagesStillShowIt) {
  const RenderResult r = shared_renderer().render(with_profile(), RenderOptions{200, 150, Theme::light});
  EXPECT_TRUE(r.layout.compact);
  EXPECT_FALSE(r.layout.profile.empty());
  EXPECT_LE(r.layout.profile.y1, 150);
}

}  // namespace
}  // namespace hstsim::render::test
