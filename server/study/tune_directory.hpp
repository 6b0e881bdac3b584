#pragma once
// A tune's output directory and its life: started, interrupted, resumed, finished.
//
//   tune.json            the spec (the campaign embedded) first, so that --resume needs nothing
//                        else; at the end also the optimizer's end, the best candidate and the
//                        report (start against best on the tuning set, on the validation
//                        campaign and on the base scenario alone), the wall time
//   tune.csv             one row per evaluation, in the order the optimizer asked for them
//                        (tune_csv.hpp): byte-identical whatever --jobs, since no wall time is in it
//   tuned.scenario.json  the base scenario with the best values: `hstsim run` on it writes the
//                        report's nominal metrics
//   slurm/LABEL/         with TuneOptions::slurm: each campaign's job array (slurm_array.hpp)

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "server/render/renderer.hpp"
#include "server/study/slurm_array.hpp"
#include "server/study/tune_plan.hpp"
#include "server/study/tune_optimizer.hpp"

namespace hstsim::study {

struct TuneProgress {
  std::size_t evaluations = 0;   // done (replayed ones included)
  std::uint64_t budget = 0;
  std::size_t ran = 0;           // evaluated by this call
  double best = std::numeric_limits<double>::quiet_NaN();  // the best feasible objective so far
  std::uint64_t samples_done = 0, samples = 0;  // of the running evaluation (none counted on Slurm)
  bool on_slurm = false;         // each campaign runs as a Slurm job array (TuneOptions::slurm)
  double elapsed_s = 0.0;
  std::string phase = "tuning";  // tuning | validating
};

struct TuneOptions {
  int jobs = 1;
  const std::atomic<bool>* stop = nullptr;
  codec::PluginLoader plugins;
  std::function<void(const TuneProgress&)> on_progress;  // from the tuning thread
  /// Draws the plots at the end; null = none (said in `warnings`).
  std::function<render::Renderer*()> renderer;
  /// Set: every campaign of the tune (evaluations and validation) runs as a Slurm job array in
  /// DIR/slurm/<evaluation-K | validation-start | ...>; how a tune runs, not what it is, so it
  /// is not in tune.json and may change on --resume.
  std::optional<SlurmArray> slurm;
};

struct TuneResult {
  bool complete = false;  // the optimizer ended and the report is written
  bool feasible = false;  // some candidate was feasible (else no tuned.scenario.json)
  TuneProgress progress;
  std::string ended;      // the optimizer's end (budget, converged, stopped)
  std::vector<std::string> warnings;  // plots that could not be drawn
};

/// Starts `spec` in `dir`, which must not hold a tune. Throws Refusal for a bad spec or directory
/// before anything runs.
TuneResult start_tune(const TuneSpec& spec, const std::string& dir, const TuneOptions& options);

/// Goes on with the tune in `dir`: replays its tune.csv into the optimizer, then evaluates what
/// follows. Throws Refusal when `dir` holds no tune.
TuneResult resume_tune(const std::string& dir, const TuneOptions& options);

/// tune.csv's header and rows (the plan decides the columns).
std::string tune_csv_header(const TunePlan& plan);
std::string tune_csv_row(std::size_t index, const Evaluation& e);
/// A row read back; throws std::runtime_error naming the row when it is not one of this plan's.
Evaluation tune_csv_parse(const TunePlan& plan, const std::string& row);

}  // namespace hstsim::study
