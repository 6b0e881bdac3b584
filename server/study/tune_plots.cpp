#include "server/study/tune_plots.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "server/render/axis_ticks.hpp"
#include "server/study/campaign_plots.hpp"

namespace hstsim::study {

namespace fs = std::filesystem;
using render::Figure;

namespace {

std::string headline(const TunePlan& plan, const std::string& what) {
  return plan.campaign().base().value("name", std::string("scenario")) + ": " + plan.optimizer().name + ", " + what;
}

void write_png(render::Renderer& renderer, const Figure& f, const fs::path& file) {
  const std::vector<std::uint8_t> png = renderer.render_png(f, render::RenderOptions{});
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

Figure convergence_figure(const TunePlan& plan, const std::vector<Evaluation>& evaluations) {
  const MetricAxis axis = metric_axis(plan.spec().objective);
  Figure f;
  f.title = headline(plan, std::to_string(evaluations.size()) + " evaluations of " + plan.spec().over + " over " +
                               std::to_string(plan.campaign().total()) + " samples");
  f.x_label = "evaluation";
  render::Panel p;
  p.title = "convergence (infeasible evaluations left out)";
  p.y_label = plan.spec().over + " of " + axis.title;
  render::Series tried, best;
  tried.label = "feasible evaluation";
  tried.markers = true;
  tried.color = 1;
  best.label = "best so far";
  best.color = 0;
  double so_far = NAN;
  for (std::size_t k = 0; k < evaluations.size(); ++k) {
    const Evaluation& e = evaluations[k];
    if (e.feasible && std::isfinite(e.objective)) {
      tried.t.push_back(static_cast<double>(k));
      tried.v.push_back(e.objective * axis.scale);
      if (!(so_far <= e.objective)) so_far = e.objective;
    }
    if (std::isfinite(so_far)) {
      best.t.push_back(static_cast<double>(k));
      best.v.push_back(so_far * axis.scale);
    }
  }
  f.t0 = 0.0;
  f.t1 = static_cast<double>(std::max<std::size_t>(1, evaluations.size() - (evaluations.empty() ? 0 : 1)));
  p.series.push_back(std::move(best));
  p.series.push_back(std::move(tried));
  f.panels.push_back(std::move(p));
  return f;
}

Figure validation_ecdf_figure(const TunePlan& plan, const Evaluation& start, const Evaluation& best) {
  return ecdf_figure_of(headline(plan, "validation, " + std::to_string(plan.validation().samples) + " samples, seed " +
                                           std::to_string(plan.validation().seed)),
                        plan.spec().objective, "finished validation runs",
                        {{"start (" + std::to_string(start.stats.finished) + " finished)", start.values},
                         {"best (" + std::to_string(best.stats.finished) + " finished)", best.values}});
}

void write_tune_plots(const TunePlan& plan, const std::vector<Evaluation>& evaluations, const Evaluation& start_validation,
                      const Evaluation& best_validation, const std::string& dir, render::Renderer& renderer) {
  const fs::path plots = fs::path(dir) / "plots";
  std::error_code ec;
  fs::create_directories(plots, ec);
  if (ec) throw std::runtime_error("cannot create " + plots.string() + ": " + ec.message());
  write_png(renderer, convergence_figure(plan, evaluations), plots / "convergence.png");
  write_png(renderer, validation_ecdf_figure(plan, start_validation, best_validation), plots / "ecdf-validation.png");
}

}  // namespace hstsim::study
