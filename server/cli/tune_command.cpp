// hstsim tune: gains (any number field) tuned over a campaign's samples by an NLopt optimizer,
// then checked on a validation campaign. Everything a tune is and does lives in server/study;
// this file turns the command line into a spec, wires SIGINT/SIGTERM to a clean stop, draws
// the progress bar and says how it ended.

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "engine/plugin/plugin_library.hpp"
#include "server/cli/cli_options.hpp"
#include "server/cli/progress_bar.hpp"
#include "server/cli/study_command.hpp"
#include "server/study/results_table.hpp"
#include "server/study/tune_directory.hpp"

namespace hstsim::cli {

namespace fs = std::filesystem;

namespace {

std::string tune_progress_text(const study::TuneProgress& p) {
  const double per_eval = p.ran > 0 ? p.elapsed_s / static_cast<double>(p.ran) : 0.0;
  const double left = static_cast<double>(p.budget > p.evaluations ? p.budget - p.evaluations : 0);
  std::string best = std::isfinite(p.best) ? study::format_number(p.best) : "none feasible";
  std::string text = p.phase == "validating" ? "validating start and best" :
                     "evaluation " + std::to_string(p.evaluations + 1) + "/" + std::to_string(p.budget);
  text += p.on_slurm ? std::string(" on Slurm") : ", sample " + std::to_string(p.samples_done) + "/" + std::to_string(p.samples);
  text += ", best " + best;
  if (p.phase != "validating") text += ", ETA " + (per_eval > 0 ? duration_text(per_eval * left) : std::string("?"));
  return text;
}

/// The spec of the command line: --spec with the options overriding it, or --campaign and --param.
study::TuneSpec spec_of(const TuneOptions& o) {
  study::TuneSpec s;
  if (!o.spec.empty()) {
    if (!o.campaign.empty()) throw Refusal("--spec", "give --campaign or --spec, not both");
    s = study::load_tune_spec(o.spec);
  } else {
    if (o.campaign.empty()) throw Refusal("--campaign", "give --campaign (with --param) or --spec, or --resume DIR");
    s.campaign = study::load_tune_campaign(o.campaign, "--campaign");
  }
  if (!o.params.empty()) s.params = o.params;
  if (o.objective) s.objective = *o.objective;
  if (o.over) s.over = *o.over;
  if (!o.constraints.empty()) s.constraints = o.constraints;
  if (o.optimizer) s.optimizer = *o.optimizer;
  if (o.budget) s.budget = *o.budget;
  if (o.seed) s.seed = *o.seed;
  if (o.validate_seed) s.validate_seed = o.validate_seed;
  if (o.validate_samples) s.validate_samples = o.validate_samples;
  if (o.samples) s.campaign.samples = *o.samples;
  if (o.duration) s.campaign.duration = o.duration;
  return s;
}

/// --slurm and its options: how the tune's campaigns run, so they go with --resume as well.
std::optional<study::SlurmArray> slurm_of(const TuneOptions& o) {
  if (o.slurm.empty()) {
    if (o.slurm_shards) throw Refusal("--slurm-shards", "goes with --slurm SCRIPT");
    if (!o.slurm_options.empty()) throw Refusal("--slurm-opt", "goes with --slurm SCRIPT");
    return std::nullopt;
  }
  std::error_code ec;
  if (!fs::is_regular_file(o.slurm, ec)) throw Refusal("--slurm", "no file " + o.slurm + ": give the array task script, e.g. docker/slurm/campaign-array.sbatch");
  study::SlurmArray s;
  s.script = fs::absolute(o.slurm).string();
  if (o.slurm_shards) s.shards = *o.slurm_shards;
  s.sbatch_options = o.slurm_options;
  // The tasks run this very binary, so that their rows are the ones a local evaluation makes.
  s.hstsim = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw std::runtime_error("cannot find this binary (/proc/self/exe): " + ec.message());
  return s;
}

}  // namespace

int tune_command(const TuneOptions& o) {
  study::TuneOptions run;
  run.jobs = o.jobs > 0 ? o.jobs : usable_cores();
  run.stop = stop_flag();
  run.plugins = load_plugin_library;
  run.renderer = lazy_renderer("tune");
  ProgressBar bar(o.progress);
  run.on_progress = [&bar](const study::TuneProgress& p) {
    if (bar.due()) bar.update(p.budget ? static_cast<double>(p.evaluations) / p.budget : 1.0, tune_progress_text(p));
  };
  std::string dir = o.out;
  return guarded("tune", [&] {
    run.slurm = slurm_of(o);
    study::TuneResult r;
    if (!o.resume.empty()) {
      if (!o.spec.empty() || !o.campaign.empty() || !o.params.empty() || o.objective || o.over || !o.constraints.empty() ||
          o.optimizer || o.budget || o.seed || o.validate_seed || o.validate_samples || o.samples || o.duration || !o.out.empty())
        throw Refusal("--resume", "takes the tune from " + o.resume + "/tune.json: only --jobs, --quiet and the --slurm options go with it");
      dir = o.resume;
      catch_stop_signals();
      r = study::resume_tune(o.resume, run);
    } else {
      if (o.out.empty()) throw Refusal("--out", "is required: the directory the tune writes");
      const study::TuneSpec spec = spec_of(o);
      catch_stop_signals();
      r = study::start_tune(spec, o.out, run);
    }
    bar.done(r.progress.budget ? static_cast<double>(r.progress.evaluations) / r.progress.budget : 1.0, tune_progress_text(r.progress));
    for (const std::string& w : r.warnings) std::fprintf(stderr, "hstsim tune: %s\n", w.c_str());
    if (!r.complete) {
      std::fprintf(stderr, "hstsim tune: stopped after %zu evaluations, kept in %s/tune.csv; go on with: hstsim tune --resume %s\n",
                   r.progress.evaluations, dir.c_str(), dir.c_str());
      return 130;
    }
    if (!r.feasible) {
      std::fprintf(stderr, "hstsim tune: %zu evaluations (%s), none feasible: see the reason column of %s/tune.csv\n",
                   r.progress.evaluations, r.ended.c_str(), dir.c_str());
      return 1;
    }
    std::fprintf(stderr, "hstsim tune: %zu evaluations (%s), best %s; %s/tune.json, %s/tuned.scenario.json\n", r.progress.evaluations,
                 r.ended.c_str(), study::format_number(r.progress.best).c_str(), dir.c_str(), dir.c_str());
    return r.warnings.empty() ? 0 : 1;
  });
}

}  // namespace hstsim::cli
