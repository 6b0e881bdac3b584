#pragma once
// The plots of a campaign, drawn by our off-screen renderer (server/render):
//   plots/ecdf-<rank_by>.png             the empirical distribution of the ranking metric, one
//                                        step curve per controller (finished runs)
//   plots/<column>-vs-<rank_by>.png      per varied parameter, a scatter of the drawn value
//                                        against the ranking metric, one colour per controller
// Lengths in mm, forces in kN. Words and booleans drawn from a choice are placed at their index
// in the choice (the axis title says which is which).

#include <functional>
#include <string>
#include <vector>

#include "server/render/figure.hpp"
#include "server/render/renderer.hpp"
#include "server/study/campaign.hpp"
#include "server/study/campaign_directory.hpp"
#include "server/study/campaign_table.hpp"

namespace hstsim::study {

/// How a metric is shown: its axis title and the factor from SI to that unit.
struct MetricAxis {
  std::string title;  // "max |e| after 100 s [mm]"
  double scale = 1.0;
};
MetricAxis metric_axis(const std::string& metric);

/// An empirical distribution per curve (values in SI; unsorted), a step curve each.
struct EcdfCurve {
  std::string label;
  std::vector<double> values;
};
render::Figure ecdf_figure_of(const std::string& title, const std::string& metric, const std::string& what,
                              const std::vector<EcdfCurve>& curves);
render::Figure ecdf_figure(const Campaign& campaign, const std::vector<ControllerRows>& table);
/// The scatter of vary entry `vary` against the ranking metric.
render::Figure scatter_figure(const Campaign& campaign, const std::vector<ControllerRows>& table, std::size_t vary);

/// The plots' file names (relative to the campaign directory), in the order written.
std::vector<std::string> plot_files(const Campaign& campaign);

/// Renders every plot into dir/plots/ (1280 x 720, light theme). Throws render::RenderError or
/// std::runtime_error.
void write_campaign_plots(const Campaign& campaign, const std::vector<ControllerRows>& table, const std::string& dir,
                          render::Renderer& renderer);

/// hstsim batch's plotter: the renderer made on first use; none there ("no off-screen
/// renderer") is thrown as the warning's reason.
CampaignPlotter campaign_plotter(std::function<render::Renderer*()> renderer);

}  // namespace hstsim::study
