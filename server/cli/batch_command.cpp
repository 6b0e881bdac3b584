// hstsim batch and hstsim batch-merge: campaigns. Everything a campaign is and does lives in
// server/study; this file turns the command line into a spec, wires SIGINT/SIGTERM to a clean
// stop, draws the progress bar and says how it ended.

#include <cstdio>
#include <memory>

#include "engine/plugin/plugin_library.hpp"
#include "server/cli/cli_options.hpp"
#include "server/cli/progress_bar.hpp"
#include "server/cli/study_command.hpp"
#include "server/codec/json_reader.hpp"
#include "server/render/renderer.hpp"
#include "server/study/campaign.hpp"
#include "server/study/campaign_directory.hpp"
#include "server/study/campaign_flags.hpp"
#include "server/study/campaign_plots.hpp"

namespace hstsim::cli {

namespace {

std::string progress_text(const study::Progress& p) {
  char buf[160];
  const double rate = p.elapsed_s > 0 ? static_cast<double>(p.ran) / p.elapsed_s : 0.0;
  const double eta = rate > 0 ? static_cast<double>(p.total - p.done) / rate : 0.0;
  std::snprintf(buf, sizeof buf, "%llu/%llu samples, %llu failed, %.1f/s, ETA %s", static_cast<unsigned long long>(p.done),
                static_cast<unsigned long long>(p.total), static_cast<unsigned long long>(p.failed), rate,
                rate > 0 ? duration_text(eta).c_str() : "?");
  return buf;
}

int report(const char* cmd, const std::string& dir, const study::BatchResult& r, bool shard, ProgressBar& bar) {
  bar.done(r.progress.total ? static_cast<double>(r.progress.done) / r.progress.total : 1.0, progress_text(r.progress));
  for (const std::string& w : r.warnings) std::fprintf(stderr, "hstsim %s: %s\n", cmd, w.c_str());
  if (!r.error.empty()) {
    std::fprintf(stderr, "hstsim %s: %s; the rows written so far are kept: hstsim batch --resume %s\n", cmd, r.error.c_str(), dir.c_str());
    return 1;
  }
  const auto& p = r.progress;
  if (!r.complete) {
    std::fprintf(stderr, "hstsim %s: stopped with %llu of %llu samples in %s/results.csv; finish with: hstsim batch --resume %s\n",
                 cmd, static_cast<unsigned long long>(p.done), static_cast<unsigned long long>(p.total), dir.c_str(), dir.c_str());
    return 130;
  }
  if (shard)
    std::fprintf(stderr, "hstsim %s: shard complete, %llu samples (%llu failed) in %s/results.csv; combine the shards with hstsim batch-merge\n",
                 cmd, static_cast<unsigned long long>(p.total), static_cast<unsigned long long>(p.failed), dir.c_str());
  else
    std::fprintf(stderr, "hstsim %s: %llu samples, %llu runs not finished (diverged, invalid or failed); %s/summary.json\n", cmd,
                 static_cast<unsigned long long>(p.total), static_cast<unsigned long long>(r.runs_not_finished), dir.c_str());
  return r.warnings.empty() ? 0 : 1;
}

}  // namespace

int batch_command(const BatchOptions& o) {
  study::BatchOptions run;
  run.jobs = o.jobs > 0 ? o.jobs : usable_cores();
  run.stop = stop_flag();
  ProgressBar bar(o.progress);
  run.on_progress = [&bar](const study::Progress& p) {
    if (bar.due()) bar.update(p.total ? static_cast<double>(p.done) / p.total : 1.0, progress_text(p));
  };
  run.plots.draw = study::campaign_plotter(lazy_renderer("batch"));
  run.plugins = load_plugin_library;
  return guarded("batch", [&] {
    if (!o.resume.empty()) {
      if (o.campaign.any() || !o.shard.empty() || !o.out.empty())
        throw Refusal("--resume", "takes the campaign from " + o.resume + "/campaign.json: only --jobs and --quiet go with it");
      catch_stop_signals();
      const study::BatchResult r = study::resume_campaign(o.resume, run);
      return report("batch", o.resume, r, study::read_campaign_record(o.resume).shard.count > 1, bar);
    }
    if (o.out.empty()) throw Refusal("--out", "is required: the directory the campaign writes");
    const study::Shard shard = o.shard.empty() ? study::Shard{} : study::parse_shard(o.shard);
    const study::CampaignSpec spec = study::campaign_spec_of(o.campaign, load_plugin_library);
    catch_stop_signals();
    const study::BatchResult r = study::start_campaign(spec, shard, o.out, run);
    return report("batch", o.out, r, shard.count > 1, bar);
  });
}

int batch_merge_command(const BatchMergeOptions& o) {
  return guarded("batch-merge", [&] {
    const study::BatchResult r = study::merge_campaigns(
        o.shard_dirs, o.out, {study::campaign_plotter(lazy_renderer("batch-merge"))}, load_plugin_library);
    ProgressBar quiet(false);
    return report("batch-merge", o.out, r, false, quiet);
  });
}

}  // namespace hstsim::cli
