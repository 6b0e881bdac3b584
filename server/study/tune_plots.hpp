#pragma once
// The plots of a tune, drawn by our off-screen renderer as a campaign's are:
//   plots/convergence.png      the objective of every feasible evaluation (dots) and the best so
//                              far (a line) against the evaluation's number
//   plots/ecdf-validation.png  the empirical distribution of the objective metric over the
//                              validation campaign's samples, start and best

#include <string>
#include <vector>

#include "server/render/figure.hpp"
#include "server/render/renderer.hpp"
#include "server/study/tune_optimizer.hpp"

namespace hstsim::study {

render::Figure convergence_figure(const TunePlan& plan, const std::vector<Evaluation>& evaluations);
render::Figure validation_ecdf_figure(const TunePlan& plan, const Evaluation& start, const Evaluation& best);

/// Renders both into dir/plots/ (1280 x 720, light theme). Throws render::RenderError or
/// std::runtime_error.
void write_tune_plots(const TunePlan& plan, const std::vector<Evaluation>& evaluations, const Evaluation& start_validation,
                      const Evaluation& best_validation, const std::string& dir, render::Renderer& renderer);

}  // namespace hstsim::study
