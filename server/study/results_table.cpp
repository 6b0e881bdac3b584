#include "server/study/results_table.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace hstsim::study {

using nlohmann::json;

const std::vector<std::string>& result_fixed_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> names;
    for (const ResultColumn& col : results_columns({}, {}))
      if (col.role != ResultColumnRole::metric) names.push_back(col.name);
    return names;
  }();
  return c;
}

const std::vector<std::string>& result_metric_columns() {
  static const std::vector<std::string> c = {"max_abs_e",   "rms_e",     "max_abs_e_after_100s", "final_abs_e",
                                             "max_abs_ev",  "max_abs_F", "chattering_hz",        "steps",
                                             "sim_time",    "diverged_at", "refused_commands",     "saturated_s",
                                             // The ride (engine/MODEL.md, "Energy, comfort and stops").
                                             "traction_energy_kwh", "braking_energy_kwh", "energy_drawn_kwh",
                                             "energy_returned_kwh", "energy_net_kwh", "distance_km",
                                             "energy_net_kwh_per_km", "max_abs_jerk", "rms_jerk",
                                             "jerk_above_comfort_s", "worst_delay_s", "worst_stop_error_m",
                                             "stations_missed"};
  return c;
}

const std::vector<std::string>& result_excluded_report_keys() {
  // wall_s and steps_per_second measure the machine (identical campaigns would differ);
  // saturated_s_per_motor has one entry per motor, and the motors may be drawn: its total
  // saturated_s is the column; stations has one entry per stop, its worst figures are columns.
  static const std::vector<std::string> c = {"wall_s", "steps_per_second", "scenario", "controller", "status", "reason",
                                             "saturated_s_per_motor", "stations"};
  return c;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool row_sample(const std::string& line, std::uint64_t& sample) {
  const auto comma = line.find(',');
  const std::size_t end = comma == std::string::npos ? line.size() : comma;
  const auto r = std::from_chars(line.data(), line.data() + end, sample);
  return r.ec == std::errc() && r.ptr == line.data() + end && end > 0;
}

std::vector<ResultColumn> results_columns(const std::vector<std::string>& vary_names, const std::vector<ColumnKind>& vary_kinds) {
  using R = ResultColumnRole;
  std::vector<ResultColumn> cols = {{"sample", ColumnKind::number, R::sample}};
  for (std::size_t k = 0; k < vary_names.size(); ++k) cols.push_back({vary_names[k], vary_kinds[k], R::drawn, k});
  cols.push_back({"controller", ColumnKind::text, R::controller});
  cols.push_back({"status", ColumnKind::text, R::status});
  for (const std::string& m : result_metric_columns()) cols.push_back({m, ColumnKind::number, R::metric});
  cols.push_back({"message", ColumnKind::text, R::message});
  return cols;
}

std::string results_header(const std::vector<std::string>& vary_columns) {
  std::string h;
  for (const ResultColumn& c : results_columns(vary_columns, std::vector<ColumnKind>(vary_columns.size(), ColumnKind::number))) {
    if (!h.empty()) h += ',';
    h += csv_field(c.name);
  }
  return h;
}

std::vector<ColumnKind> results_column_kinds(const std::vector<ColumnKind>& vary_kinds) {
  std::vector<ColumnKind> kinds;
  for (const ResultColumn& c : results_columns(std::vector<std::string>(vary_kinds.size()), vary_kinds)) kinds.push_back(c.kind);
  return kinds;
}

namespace {

std::string value_text(const json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) return format_number(v.get<double>());
  if (v.is_string()) return csv_field(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_null()) return "";
  return csv_field(v.dump());
}

}  // namespace

void append_result_row(std::string& out, std::uint64_t sample, const std::vector<json>& values,
                       const std::string& controller, const std::string& status, const json& report,
                       const std::string& message) {
  out += std::to_string(sample);
  for (const json& v : values) {
    out += ',';
    out += value_text(v);
  }
  out += ',';
  out += csv_field(controller);
  out += ',';
  out += status;
  for (const std::string& m : result_metric_columns()) {
    out += ',';
    if (!report.is_object()) continue;
    auto it = report.find(m);
    if (it == report.end()) continue;
    if (m == "refused_commands") out += std::to_string(it->size());
    else out += value_text(*it);
  }
  out += ',';
  out += csv_field(message);
  out += '\n';
}

}  // namespace hstsim::study
