#pragma once
// summary.json and worst/ of a campaign, from its results table.
//
// summary.json, per controller: count (rows), finished, diverged, invalid, error, and for each of
// max_abs_e_after_100s, final_abs_e, rms_e, max_abs_F (SI units, as metrics.json) p5, p50, p95
// and max over the finished rows (percentiles as percentile_of_sorted defines them; null when
// no row finished); and the worst samples.
//
// worst/<controller>/<rank>-sample<i>.json: the K worst samples of each controller as complete
// scenario files (`hstsim run --scenario` reproduces their row): diverged runs first, the
// earliest divergence first, then the finished runs by the ranking metric (rank_by), largest
// first; ties by sample number. Invalid samples never ran and are not ranked.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "server/study/campaign.hpp"
#include "server/study/campaign_table.hpp"

namespace hstsim::study {

struct WorstSample {
  std::string controller;
  int rank = 0;  // 1 = the worst
  std::uint64_t sample = 0;
  bool diverged = false;
  double value = 0.0;  // the ranking metric
  std::string file;    // relative to the campaign directory
};

std::vector<WorstSample> select_worst(const Campaign& campaign, const std::vector<ControllerRows>& table);

/// Writes the files of `worst` under `dir` (replacing an earlier worst/). Throws std::runtime_error.
void write_worst_files(const Campaign& campaign, const std::string& dir, const std::vector<WorstSample>& worst);

nlohmann::json summary_to_json(const Campaign& campaign, const std::vector<ControllerRows>& table,
                               const std::vector<WorstSample>& worst);

}  // namespace hstsim::study
