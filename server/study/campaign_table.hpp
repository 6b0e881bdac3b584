#pragma once
// results.csv read back into the few numbers the summary and the plots need, per controller:
// 8 bytes per finished row for each summarised metric, the ranking metric and each varied value
// (64 bytes with three varied fields), and the K worst rows; nothing else. Everything after the runs is computed from results.csv alone,
// so that a merged campaign and an unsharded one give the same files by construction.

#include <cstdint>
#include <string>
#include <vector>

#include "server/study/campaign.hpp"

namespace hstsim::study {

/// The metrics summary.json reports, in its order.
const std::vector<std::string>& summary_metrics();

struct ControllerRows {
  std::string name;
  std::uint64_t count = 0, finished = 0, diverged = 0, invalid = 0, error = 0;
  /// Finished rows: per summary metric, its values (unsorted, table order).
  std::vector<std::vector<double>> metric;
  /// Finished rows: the ranking metric, and per vary entry the drawn value as a number (the
  /// index of the choice for words and booleans).
  std::vector<double> rank;
  std::vector<std::vector<double>> drawn;
  /// The worst rows that ran (finished or diverged), at most spec().worst of them, worst first:
  /// diverged before finished, the earliest divergence first, then the largest ranking metric;
  /// ties by sample number.
  struct Ran {
    std::uint64_t sample;
    bool diverged;
    double diverged_at;  // s
    double rank;
  };
  std::vector<Ran> worst;
};

/// The order of ControllerRows::worst: true when `a` is worse than `b`.
bool worse_than(const ControllerRows::Ran& a, const ControllerRows::Ran& b);

/// The controllers in the order they first appear in the table.
std::vector<ControllerRows> read_campaign_table(const Campaign& campaign, const std::string& results_csv);

/// The percentile p in [0, 1] of sorted values (n >= 1) by linear interpolation between order
/// statistics: h = (n - 1) p, x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]) (Hyndman
/// and Fan's definition 7, the default of numpy.percentile and R's quantile).
double percentile_of_sorted(const std::vector<double>& sorted, double p);

}  // namespace hstsim::study
