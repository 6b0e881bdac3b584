// Golden images, one per theme, under assets/golden/. A small tolerance absorbs rasteriser and
// FreeType differences between machines; anything a person would notice fails.
//
// To refresh after an intended change of the look (then look at the new files before committing):
//   HSTSIM_UPDATE_GOLDEN=1 ctest --test-dir build/<dir> -R Golden
// On a mismatch the test writes <name>.actual.png and <name>.diff.png into its build directory.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "render_fixture.hpp"

#ifndef HSTSIM_GOLDEN_DIR
#error "HSTSIM_GOLDEN_DIR must name assets/golden"
#endif

namespace hstsim::render::test {
namespace {

constexpr int kChannelTolerance = 24;          // a pixel differs when a channel is off by more
constexpr double kMaxDifferingFraction = 0.002;  // of the pixels
constexpr double kMaxMeanAbsDiff = 0.5;          // per channel, 0..255

struct Diff {
  double differing_fraction = 0;
  double mean_abs = 0;
  Image picture;  // differing pixels red on a faded copy
};

Diff compare(const Image& a, const Image& b) {
  Diff d;
  d.picture = a;
  long long differing = 0;
  double sum = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const Rgba p = a.at(x, y), q = b.at(x, y);
      const int dr = std::abs(p.r - q.r), dg = std::abs(p.g - q.g), db = std::abs(p.b - q.b);
      sum += dr + dg + db;
      const bool off = std::max({dr, dg, db}) > kChannelTolerance;
      differing += off;
      std::uint8_t* px = &d.picture.rgb[(static_cast<std::size_t>(y) * a.width + x) * 3];
      if (off) {
        px[0] = 255, px[1] = 0, px[2] = 0;
      } else {
        for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>(191 + px[k] / 4);
      }
    }
  const double n = static_cast<double>(a.width) * a.height;
  d.differing_fraction = differing / n;
  d.mean_abs = sum / (3 * n);
  return d;
}

void check_golden(Theme theme, const std::string& name) {
  const RenderOptions opt{800, 450, theme};
  const std::vector<std::uint8_t> png = shared_renderer().render_png(golden_figure(), opt);
  const Image actual = decode_png(png);
  const std::filesystem::path golden = std::filesystem::path(HSTSIM_GOLDEN_DIR) / (name + ".png");
  const char* update = std::getenv("HSTSIM_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::filesystem::create_directories(golden.parent_path());
    write_png(golden.string(), actual);
    GTEST_SKIP() << "refreshed " << golden << "; review it before committing";
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " is missing: run with HSTSIM_UPDATE_GOLDEN=1 to create it";
  const Image expected = read_png(golden.string());
  ASSERT_EQ(expected.width, actual.width);
  ASSERT_EQ(expected.height, actual.height);
  const Diff d = compare(actual, expected);
  if (d.differing_fraction > kMaxDifferingFraction || d.mean_abs > kMaxMeanAbsDiff) {
    write_png(name + ".actual.png", actual);
    write_png(name + ".diff.png", d.picture);
  }
  EXPECT_LE(d.differing_fraction, kMaxDifferingFraction)
      << "see " << std::filesystem::absolute(name + ".diff.png") << " (refresh: HSTSIM_UPDATE_GOLDEN=1)";
  EXPECT_LE(d.mean_abs, kMaxMeanAbsDiff);
}

TEST(Golden, LightTheme) { check_golden(Theme::light, "track_light"); }
TEST(Golden, PrintTheme) { check_golden(Theme::print, "track_print"); }

TEST(Golden, ComparisonCatchesAVisibleChange) {
  // The tolerance is not so loose that it would pass a shifted curve: move every series of the
  // golden figure by a tenth of its panel and compare with the unshifted image.
  Figure shifted = golden_figure();
  for (Panel& p : shifted.panels) {
    p.y_min = -1.0;
    p.y_max = 40.0;
  }
  Figure fixed = shifted;
  for (Series& s : shifted.panels[0].series)
    for (double& v : s.v) v += 4.0;
  const RenderOptions opt{800, 450, Theme::light};
  const Diff d = compare(decode_png(shared_renderer().render_png(shifted, opt)),
                         decode_png(shared_renderer().render_png(fixed, opt)));
  EXPECT_GT(d.differing_fraction, kMaxDifferingFraction);
}

TEST(Golden, SameFigureTwiceIsBitIdentical) {
  const RenderOptions opt{800, 450, Theme::light};
  EXPECT_EQ(shared_renderer().render_png(golden_figure(), opt), shared_renderer().render_png(golden_figure(), opt));
}

}  // namespace
}  // namespace hstsim::render::test
