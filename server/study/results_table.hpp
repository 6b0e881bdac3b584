#pragma once
// results.csv: one row per sample and controller, in sample order, then controller order.
//
//   sample, <one column per vary entry>, controller, status, <metrics>, message
//
// status is finished, diverged, invalid (the drawn scenario failed validation: the metrics are
// empty and message holds every validation error) or error (an unexpected failure of the run
// itself, with its message). The metrics are those of `hstsim run`'s metrics.json, with the same
// names: every figure of merit, steps, sim_time, diverged_at (empty unless diverged) and
// refused_commands (how many scheduled commands the run refused; their text goes to message,
// as does a divergence's reason), then the ride's energy, jerk and stop figures (nan for the
// worst delay and stopping error without a line). metrics.json's wall_s and steps_per_second
// are left out: they measure the machine, not the run, and would make two identical campaigns
// differ.
//
// Numbers are written in the shortest form that reads back to the same double (as trace.csv),
// text fields quoted as RFC 4180 says when they hold a comma or a quote. A row is one line.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "server/codec/csv_fields.hpp"

namespace hstsim::study {

/// sample, controller, status, message: the columns that are not drawn values or metrics.
const std::vector<std::string>& result_fixed_columns();
/// The metrics, in column order.
const std::vector<std::string>& result_metric_columns();
/// metrics.json keys deliberately not in the table (wall_s, steps_per_second) or in other
/// columns (scenario, controller, status, reason).
const std::vector<std::string>& result_excluded_report_keys();

/// What a column holds: numbers (an empty cell holds none) or text.
enum class ColumnKind { number, text };

/// What a column is, by its place in the row.
enum class ResultColumnRole { sample, drawn, controller, status, metric, message };
struct ResultColumn {
  std::string name;
  ColumnKind kind;
  ResultColumnRole role;
  std::size_t drawn = 0;  // of a drawn value: the index of its vary entry
};
/// The table's columns in order, given the names and kinds of the vary columns: the header, the
/// kinds and every other view of the table (results.mat) are read off this.
std::vector<ResultColumn> results_columns(const std::vector<std::string>& vary_names, const std::vector<ColumnKind>& vary_kinds);

/// The header line (without newline).
std::string results_header(const std::vector<std::string>& vary_columns);
/// The kind of each column of the header, in its order, given those of the vary columns:
/// sample and the metrics are numbers, controller, status and message text.
std::vector<ColumnKind> results_column_kinds(const std::vector<ColumnKind>& vary_kinds);

/// One row (with its newline). `report` is run_report_to_json's object, or null for an invalid
/// sample; `message` may be empty.
void append_result_row(std::string& out, std::uint64_t sample, const std::vector<nlohmann::json>& values,
                       const std::string& controller, const std::string& status, const nlohmann::json& report,
                       const std::string& message);

/// The table's fields are quoted and split as every hstsim CSV (server/codec/csv_fields.hpp).
using codec::csv_field;
using codec::split_csv_line;
/// The sample id at the start of a row; false when the line does not start with one.
bool row_sample(const std::string& line, std::uint64_t& sample);

/// A number as the table writes it: shortest round trip, integers without a point.
std::string format_number(double v);

}  // namespace hstsim::study
