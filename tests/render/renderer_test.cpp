// The renderer as a component: PNG format and size, context reuse across sizes, failures as
// RenderError (never a crash), and the EGL back end drawing what OSMesa draws.

#include <gtest/gtest.h>

#include <string>
#include <thread>

#include <png.h>

#include <cmath>
#include <limits>

#include "render_fixture.hpp"
#include "server/render/gl_context.hpp"

namespace hstsim::render::test {
namespace {

Figure small_figure() {
  Figure f;
  f.t0 = 0;
  f.t1 = 10;
  Panel p;
  p.y_label = "y [m]";
  Series s{"y", {}, {}, -1, false};
  for (int i = 0; i <= 100; ++i) {
    s.t.push_back(i * 0.1);
    s.v.push_back(std::cos(i * 0.1));
  }
  p.series.push_back(s);
  f.panels.push_back(p);
  return f;
}

TEST(Renderer, WritesAn8BitRgbPngOfTheRequestedSize) {
  for (auto [w, h] : {std::pair{1280, 720}, std::pair{64, 64}, std::pair{333, 217}, std::pair{4096, 300}, std::pair{300, 4096}}) {
    const std::vector<std::uint8_t> png = shared_renderer().render_png(small_figure(), RenderOptions{w, h, Theme::light});
    const Image img = decode_png(png);
    EXPECT_EQ(img.width, w);
    EXPECT_EQ(img.height, h);
    EXPECT_EQ(img.bit_depth, 8);
    EXPECT_EQ(img.color_type, PNG_COLOR_TYPE_RGB);
    // Not blank: the frame and the curve are there.
    int dark = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) dark += (img.at(x, y).r < 128);
    EXPECT_GT(dark, w / 4) << w << "x" << h;
  }
  EXPECT_EQ(shared_renderer().backend(), "osmesa");
}

TEST(Renderer, TinyImagesDropTheTextButKeepTheCurves) {
  const RenderResult r = shared_renderer().render(sine_step_spike(), RenderOptions{64, 64, Theme::light});
  EXPECT_TRUE(r.layout.compact);
  // No room is given to titles and legends, and every panel's curve is drawn in its plot.
  const Image img = decode_png(r.png);
  const ThemeStyle& style = theme_style(Theme::light);
  for (const PanelLayout& p : r.layout.panels) {
    EXPECT_GE(p.plot.height(), 2);
    EXPECT_TRUE(p.header.empty());
    int ink = 0;
    for (int y = p.plot.y0; y < p.plot.y1; ++y)
      for (int x = p.plot.x0; x < p.plot.x1; ++x) ink += blend_alpha(img.at(x, y), style.palette[0], style.plot_background) >= 0.5;
    EXPECT_GT(ink, 0) << "no curve in the panel at y = " << p.plot.y0;
  }
  const RenderResult big = shared_renderer().render(sine_step_spike(), RenderOptions{});
  EXPECT_FALSE(big.layout.compact);
}

TEST(Renderer, BadFiguresAreRenderErrorsNamingTheProblem) {
  auto message = [](const Figure& f, RenderOptions o = {}) -> std::string {
    try {
      shared_renderer().render_png(f, o);
    } catch (const RenderError& e) {
      return e.what();
    }
    return "";
  };
  Figure f = small_figure();
  EXPECT_NE(message(f, RenderOptions{10, 720, Theme::light}).find("width"), std::string::npos);
  EXPECT_NE(message(f, RenderOptions{1280, 5000, Theme::light}).find("height"), std::string::npos);
  Figure none = f;
  none.panels.clear();
  EXPECT_NE(message(none).find("no panel"), std::string::npos);
  Figure backwards = f;
  backwards.t1 = backwards.t0;
  EXPECT_NE(message(backwards).find("time window"), std::string::npos);
  Figure ragged = f;
  ragged.panels[0].series[0].v.pop_back();
  EXPECT_NE(message(ragged).find("series \"y\""), std::string::npos);
  Figure crowded = f;
  crowded.panels.assign(16, f.panels[0]);
  EXPECT_NE(message(crowded, RenderOptions{1280, 64, Theme::light}).find("too short"), std::string::npos);
  // And the renderer still works afterwards.
  EXPECT_EQ(decode_png(shared_renderer().render_png(f, RenderOptions{})).width, 1280);
}

TEST(Renderer, HostileDataIsDrawnNotCrashedOn) {
  Figure f = small_figure();
  Series& s = f.panels[0].series[0];
  s.v[3] = std::nan("");
  s.v[4] = std::numeric_limits<double>::infinity();
  s.v[5] = 1e300;
  s.v[6] = -1e300;
  Panel nan_only;
  nan_only.title = "all NaN";
  nan_only.series.push_back({"nan", std::vector<double>(10, 1.0), std::vector<double>(10, std::nan("")), -1, false});
  f.panels.push_back(nan_only);
  Panel empty;
  empty.series.push_back({});
  empty.series.push_back({"unsorted", {5, 1, 3, 2}, {1, 2, 3, 4}, 99, true});
  f.panels.push_back(empty);
  Panel fixed;
  fixed.y_min = -1;
  fixed.y_max = 1;
  fixed.series.push_back({"far outside", {0, 5, 10}, {-1e12, 1e12, -1e12}, -1, false});
  f.panels.push_back(fixed);
  const RenderResult r = shared_renderer().render(f, RenderOptions{});
  EXPECT_EQ(decode_png(r.png).height, 720);
  EXPECT_FALSE(r.layout.panels[1].has_data);
  EXPECT_TRUE(r.layout.panels[0].has_data);
}

TEST(Renderer, UnknownBackEndIsRefused) { EXPECT_THROW(make_renderer("vulkan"), RenderError); }

TEST(Renderer, EglSurfacelessDrawsWhatOsmesaDraws) {
  if (!egl_backend_compiled()) GTEST_SKIP() << "built without EGL";
  const Figure f = golden_figure();
  // On a thread of its own, as the server keeps each renderer: an EGL context made and dropped
  // on this thread would leave the shared OSMesa renderer of the later tests without its GL
  // dispatch (they then fail with GL_INVALID_OPERATION when run in one process).
  Image a;
  std::string failure;
  std::thread([&] {
    try {
      make_egl_context();
      const std::unique_ptr<Renderer> egl = make_renderer("egl");
      if (egl->backend() != "egl") throw RenderError("make_renderer(\"egl\") gave " + egl->backend());
      a = decode_png(egl->render_png(f, RenderOptions{800, 450, Theme::light}));
    } catch (const RenderError& e) {
      failure = e.what();
    }
  }).join();
  ASSERT_TRUE(failure.empty()) << "EGL surfaceless is unavailable here: " << failure
                               << " (packages libegl-dev libgl1-mesa-dri)";
  const Image b = decode_png(shared_renderer().render_png(f, RenderOptions{800, 450, Theme::light}));
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) differing += std::abs(a.rgb[i] - b.rgb[i]) > 24;
  EXPECT_LT(differing, a.rgb.size() / 500);
}

}  // namespace
}  // namespace hstsim::render::test
