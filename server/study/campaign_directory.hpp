#pragma once
// A campaign's output directory and its life: started, interrupted, resumed, finished, merged.
//
//   campaign.json   the spec with the scenario embedded, the seed, the hstsim version (and, in a
//                   shard's directory, which shard): written first, so that --resume and
//                   batch-merge need nothing else
//   results.csv     the rows, sorted by sample, streamed as samples finish (results_table.hpp);
//                   after an interruption it is sorted with gaps
//   results.resume.csv  while a resumed run goes on: its new rows, merged into results.csv at the end
//   summary.json, worst/, plots/, and results.mat when the spec's formats ask for it: written
//                   once every sample is in results.csv, from it alone (a shard writes none of
//                   them: batch-merge does, for the whole campaign)

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "server/study/campaign.hpp"
#include "server/study/campaign_table.hpp"
#include "server/study/sample_scheduler.hpp"

namespace hstsim::study {

/// Draws a complete campaign's plots into dir/plots/ (campaign_plots.hpp makes one over the
/// renderer); throws std::exception when it cannot, which becomes the warning "no plots: ...".
/// A function, so that this library runs campaigns without linking the renderer (the Python
/// module's hstsim.batch draws no plots).
using CampaignPlotter =
    std::function<void(const Campaign&, const std::vector<ControllerRows>& table, const std::string& dir)>;

/// A complete campaign's plots: drawn by `draw`, or, when it is null, none, and the warning
/// "no plots: <none_because>" says why.
struct CampaignPlots {
  CampaignPlotter draw;
  std::string none_because = "no off-screen renderer";
};

struct BatchOptions {
  int jobs = 1;
  const std::atomic<bool>* stop = nullptr;              // SIGINT/SIGTERM: stop cleanly
  std::function<void(const Progress&)> on_progress;     // from worker threads, serialised
  /// Draws the plots when the campaign is complete, or says why there are none (in `warnings`).
  CampaignPlots plots;
  /// Opens a plugin controller's library (hstsim batch); none: a plugin controller is refused.
  codec::PluginLoader plugins;
};

struct BatchResult {
  bool complete = false;     // every sample of the shard is in results.csv
  bool finished = false;     // summary.json, worst/ and plots/ written (complete and not a shard)
  Progress progress;
  std::uint64_t runs_not_finished = 0;  // when finished: rows diverged, invalid or failed
  std::string error;         // a failure to write (the rows written so far are kept)
  std::vector<std::string> warnings;
};

/// Starts `spec` (its shard) in `dir`, which must not hold a campaign. Throws Refusal
/// for a bad spec or directory, before anything runs.
BatchResult start_campaign(const CampaignSpec& spec, const Shard& shard, const std::string& dir, const BatchOptions& options);
/// The same for a campaign already checked (its plugins opened by options.plugins' loader or its own).
BatchResult start_campaign(const Campaign& campaign, const Shard& shard, const std::string& dir, const BatchOptions& options);

/// Runs the samples of the campaign in `dir` that are not in its results.csv yet, then finishes
/// it. Throws Refusal when `dir` holds no campaign this hstsim can resume.
BatchResult resume_campaign(const std::string& dir, const BatchOptions& options);

/// Combines the shard directories of one campaign into `out` (which must not hold a campaign):
/// exactly the files the unsharded campaign writes. Throws Refusal naming the
/// directory for shards of different campaigns, missing or repeated shards, unfinished shards.
BatchResult merge_campaigns(const std::vector<std::string>& shard_dirs, const std::string& out,
                            const CampaignPlots& plots, const codec::PluginLoader& plugins = {});

/// campaign.json of a directory: the spec and the shard. Throws Refusal.
struct CampaignRecord {
  CampaignSpec spec;
  Shard shard;
};
CampaignRecord read_campaign_record(const std::string& dir);

}  // namespace hstsim::study
