#pragma once
// results.mat: a campaign's results.csv as a MATLAB file, written from results.csv alone once
// every sample is in it (so a resumed or merged campaign writes the same file), through the
// codec's matio writer:
//
//   one variable per results column, named as the column (made a valid MATLAB name: faults[0].from
//   becomes faults_0__from): n x 1 double for sample, the metrics and numeric drawn values (an
//   empty cell, as an invalid row's metrics, is NaN); n x 1 cell array of char rows for the text
//   columns (controller, status, message, drawn words and booleans), as the CSV's text.
//   units, description: structs with one field per variable (SI units; what the column is, its
//   CSV name, and for drawn values the distribution and the scenario paths).
//   metadata: the scenario, samples, seed, rank_by, hstsim version, and the lists columns (the
//   CSV's names) and variables (the MAT names, in the same order).

#include <string>

#include "server/codec/mat_writer.hpp"
#include "server/study/campaign.hpp"

namespace hstsim::study {

/// The unit and a sentence for each metric column of results.csv (result_metric_columns()).
struct ResultColumnInfo {
  const char* unit;
  const char* description;
};
ResultColumnInfo result_metric_info(const std::string& metric);

/// Writes `results_csv` of `campaign` as `path` (beside it first, then renamed into place).
/// Throws std::runtime_error naming the file and the row for a row that does not read.
void write_results_mat(const Campaign& campaign, const std::string& results_csv, const std::string& path,
                       codec::MatVersion version);

}  // namespace hstsim::study
