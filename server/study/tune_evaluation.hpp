#pragma once
// A tune's evaluation of a candidate: the campaign's samples (the same draws for every
// candidate: common random numbers) under the candidate's values, on the campaign's worker pool
// (sample_scheduler.hpp), read back from the rows it writes as results.csv would hold them. A
// sample that diverges or is invalid makes the candidate infeasible, naming the first such
// sample; nothing of it throws but an interruption (TuneInterrupted) and, on Slurm, a job that
// failed (std::runtime_error naming it: the cluster's failure, not the candidate's).

#include <atomic>
#include <nlohmann/json.hpp>

#include "server/study/slurm_array.hpp"
#include "server/study/tune_optimizer.hpp"

namespace hstsim::study {

struct EvaluationOptions {
  int jobs = 1;
  const std::atomic<bool>* stop = nullptr;
  codec::PluginLoader plugins;
  /// After each sample of the running evaluation: done, total.
  std::function<void(std::uint64_t, std::uint64_t)> on_sample;
  /// Set: the samples run as this job array in `slurm_dir` instead of on `jobs` threads here.
  const SlurmArray* slurm = nullptr;
  std::string slurm_dir;
};

/// `values` (in the plan's order) on the samples of `campaign` (the plan's own or its validation).
Evaluation evaluate_on_campaign(const TunePlan& plan, const CampaignSpec& campaign, const std::vector<double>& values,
                                const EvaluationOptions& options);

/// The campaign's base scenario alone with `values`: the scenario `hstsim run` reproduces
/// (named "<base> tuned" when `tuned`), and the metrics.json it writes, wall_s and
/// steps_per_second left out.
struct NominalRun {
  nlohmann::json scenario;
  nlohmann::json metrics;
};
NominalRun run_nominal(const TunePlan& plan, const std::vector<double>& values, bool tuned);

}  // namespace hstsim::study
