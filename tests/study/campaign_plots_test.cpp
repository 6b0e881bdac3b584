// The campaign's plots, decoded and checked by pixel against the layout the renderer used: the
// ECDF's steps at the sorted values, every finished sample's dot in the scatters.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "png_image.hpp"
#include "server/render/theme_style.hpp"
#include "server/study/campaign_directory.hpp"
#include "server/study/campaign_plots.hpp"
#include "study_fixture.hpp"

namespace hstsim::study {
namespace {

namespace fs = std::filesystem;
using render::test::decode_png;
using render::test::max_alpha_near;
using render::test::read_png;

render::Renderer& renderer() {
  static const std::unique_ptr<render::Renderer> r = render::make_renderer("osmesa");
  return *r;
}

class CampaignPlots : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    campaign_ = std::make_unique<Campaign>(test::small_spec(30));
    BatchOptions o;
    o.jobs = 2;
    o.plots.draw = campaign_plotter([] { return &renderer(); });
    const BatchResult r = start_campaign(campaign_->spec(), {}, dir("c"), o);
    ASSERT_TRUE(r.finished) << r.error;
    ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
    table_ = read_campaign_table(*campaign_, dir("c") + "/results.csv");
    ASSERT_EQ(table_.size(), 1u);
    ink_ = render::theme_style(render::Theme::light).palette[0];
    paper_ = render::theme_style(render::Theme::light).plot_background;
  }
  std::unique_ptr<Campaign> campaign_;
  std::vector<ControllerRows> table_;
  render::Rgba ink_, paper_;
};

TEST_F(CampaignPlots, EveryPlotIsWrittenAsAPngOfTheDefaultSize) {
  const std::vector<std::string> files = plot_files(*campaign_);
  ASSERT_EQ(files.size(), 4u);  // the ECDF and one scatter per varied field
  EXPECT_EQ(files[0], "plots/ecdf-max_abs_e_after_100s.png");
  EXPECT_EQ(files[1], "plots/faults_0_.from-vs-max_abs_e_after_100s.png");
  for (const std::string& f : files) {
    const render::test::Image img = read_png((fs::path(dir("c")) / f).string());
    EXPECT_EQ(img.width, 1280) << f;
    EXPECT_EQ(img.height, 720) << f;
  }
}

TEST_F(CampaignPlots, TheEcdfStepsAtEverySortedValue) {
  const render::Figure f = ecdf_figure(*campaign_, table_);
  const render::RenderResult r = renderer().render(f, render::RenderOptions{});
  const render::test::Image img = decode_png(r.png);
  // The file is the same drawing.
  EXPECT_EQ(read_png(dir("c") + "/" + plot_files(*campaign_)[0]).rgb, img.rgb);
  std::vector<double> v = table_[0].rank;
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  ASSERT_GT(n, 10);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double x = r.layout.x_of(v[i] * 1e3);  // plotted in mm
    const double y = r.layout.y_of(0, (static_cast<double>(i) + 0.5) / n);
    EXPECT_GE(max_alpha_near(img, x, y, ink_, paper_, 1), 0.6) << "no step at the " << i << "-th value " << v[i];
  }
  // Below the smallest value the curve sits at 0; above the largest, at 1.
  EXPECT_GE(max_alpha_near(img, r.layout.x_of(v.back() * 1e3) + 4, r.layout.y_of(0, 1.0), ink_, paper_, 1), 0.6);
  EXPECT_LT(max_alpha_near(img, r.layout.x_of(v.front() * 1e3) - 4, r.layout.y_of(0, 0.5), ink_, paper_, 1), 0.1);
}

TEST_F(CampaignPlots, EveryFinishedSampleIsADotInEachScatter) {
  for (std::size_t k = 0; k < campaign_->columns().size(); ++k) {
    const render::Figure f = scatter_figure(*campaign_, table_, k);
    const render::RenderResult r = renderer().render(f, render::RenderOptions{});
    const render::test::Image img = decode_png(r.png);
    EXPECT_EQ(read_png(dir("c") + "/" + plot_files(*campaign_)[k + 1]).rgb, img.rgb);
    const ControllerRows& c = table_[0];
    ASSERT_EQ(c.drawn[k].size(), c.rank.size());
    for (std::size_t i = 0; i < c.rank.size(); ++i) {
      const double x = r.layout.x_of(c.drawn[k][i]), y = r.layout.y_of(0, c.rank[i] * 1e3);
      EXPECT_GE(max_alpha_near(img, x, y, ink_, paper_, 1), 0.8) << campaign_->columns()[k] << " sample row " << i;
    }
  }
}

}  // namespace
}  // namespace hstsim::study
