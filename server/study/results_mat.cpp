#include "server/study/results_mat.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <variant>

#include "hstsim_version.hpp"
#include "server/codec/json_reader.hpp"
#include "server/study/results_file.hpp"
#include "server/study/results_table.hpp"

namespace hstsim::study {

ResultColumnInfo result_metric_info(const std::string& m) {
  struct Entry {
    const char* name;
    ResultColumnInfo info;
  };
  static const Entry table[] = {
      {"max_abs_e", {"m", "largest |e|, the position tracking error"}},
      {"rms_e", {"m", "root mean square of e"}},
      {"max_abs_e_after_100s", {"m", "largest |e| for t >= 100 s, after the initial transient"}},
      {"final_abs_e", {"m", "|e| at the end of the run"}},
      {"max_abs_ev", {"m/s", "largest |e_v|, the speed tracking error"}},
      {"max_abs_F", {"N", "largest |F|, the total traction force"}},
      {"chattering_hz", {"1/s", "sign changes of nu0 per second"}},
      {"steps", {"", "integrator steps taken"}},
      {"sim_time", {"s", "simulated time reached"}},
      {"diverged_at", {"s", "when the run diverged (NaN unless it did)"}},
      {"refused_commands", {"", "how many scheduled commands the run refused (their text is in message)"}},
      {"saturated_s", {"s", "time some commanded motor spent at its traction or braking curve"}},
      {"traction_energy_kwh", {"kWh", "traction energy at the wheel, integral of F v where positive"}},
      {"braking_energy_kwh", {"kWh", "braking energy at the wheel, integral of -F v where negative"}},
      {"energy_drawn_kwh", {"kWh", "energy drawn from the line, traction / train.traction_efficiency"}},
      {"energy_returned_kwh", {"kWh", "energy returned to the line, braking x train.regen_efficiency"}},
      {"energy_net_kwh", {"kWh", "energy drawn less energy returned"}},
      {"distance_km", {"km", "distance travelled, integral of |v|"}},
      {"energy_net_kwh_per_km", {"kWh/km", "net energy per km travelled"}},
      {"max_abs_jerk", {"m/s^3", "largest |jerk| of the train over 0.1 s windows"}},
      {"rms_jerk", {"m/s^3", "root mean square of the jerk"}},
      {"jerk_above_comfort_s", {"s", "time with |jerk| above limits.comfort_jerk"}},
      {"worst_delay_s", {"s", "largest arrival delay over the stops made (NaN without a line)"}},
      {"worst_stop_error_m", {"m", "largest |stopping position error| over the stops made (NaN without a line)"}},
      {"stations_missed", {"", "stops of the line the train did not make"}},
  };
  for (const Entry& e : table)
    if (m == e.name) return e.info;
  throw std::logic_error("results.mat: no unit and description for the metric " + m);
}

namespace {

/// One results column on its way into the file.
struct Column {
  std::string csv_name, mat_name, unit, description;
  bool numeric = false;
  std::vector<double> numbers;
  std::vector<std::string> texts;
};

/// A name not taken yet: `name`, else name_1, name_2, ... (as matlab.lang.makeUniqueStrings).
std::string unique_name(const std::string& name, const std::vector<std::string>& taken) {
  auto free = [&](const std::string& n) { return std::find(taken.begin(), taken.end(), n) == taken.end(); };
  if (free(name)) return name;
  for (int k = 1;; ++k) {
    std::string suffix = "_";
    suffix += std::to_string(k);
    const std::string n = name.substr(0, 63 - suffix.size()) + suffix;
    if (free(n)) return n;
  }
}

/// What a column that is not a metric holds (a drawn value's says more: columns_of).
const char* fixed_description(ResultColumnRole role) {
  switch (role) {
    case ResultColumnRole::sample: return "sample number: its drawn values depend only on the seed and it";
    case ResultColumnRole::controller: return "the controller of the row (a compare list's name)";
    case ResultColumnRole::status:
      return "finished, diverged, invalid (the drawn scenario failed validation) or error (the run failed otherwise)";
    case ResultColumnRole::message: return "validation errors, the divergence's reason, refused commands";
    default: return "";
  }
}

std::vector<Column> columns_of(const Campaign& c) {
  std::vector<Column> cols;
  for (const ResultColumn& rc : results_columns(c.columns(), c.column_kinds())) {
    Column col{rc.name, "", "", fixed_description(rc.role), rc.kind == ColumnKind::number, {}, {}};
    if (rc.role == ResultColumnRole::drawn) {
      col.description = "drawn from " + c.distribution(rc.drawn).text + " into " + codec::join_names(c.spec().vary[rc.drawn].paths);
    } else if (rc.role == ResultColumnRole::metric) {
      const ResultColumnInfo info = result_metric_info(rc.name);
      col.unit = info.unit;
      col.description = info.description;
    }
    cols.push_back(std::move(col));
  }
  // The file's other variables keep their names.
  std::vector<std::string> taken = {"units", "description", "metadata"};
  for (Column& col : cols) {
    col.mat_name = unique_name(codec::mat_valid_name(col.csv_name), taken);
    taken.push_back(col.mat_name);
    col.description += " (results.csv column " + col.csv_name + ")";
  }
  return cols;
}

}  // namespace

void write_results_mat(const Campaign& c, const std::string& results_csv, const std::string& path, codec::MatVersion version) {
  std::vector<Column> cols = columns_of(c);
  ResultsReader in(results_csv);
  if (in.header() != results_header(c.columns())) throw std::runtime_error(results_csv + ": its columns are not this campaign's");
  std::string line;
  std::uint64_t row = 0;
  while (in.next(line)) {
    ++row;
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() != cols.size())
      throw std::runtime_error(results_csv + ": row " + std::to_string(row) + " has " + std::to_string(f.size()) + " fields, not " +
                               std::to_string(cols.size()));
    for (std::size_t k = 0; k < cols.size(); ++k) {
      Column& col = cols[k];
      if (!col.numeric) {
        col.texts.push_back(f[k]);
        continue;
      }
      // The CSV's shortest round-trip text reads back to the very double the run had.
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!f[k].empty()) {
        const auto r = std::from_chars(f[k].data(), f[k].data() + f[k].size(), v);
        if (r.ec != std::errc() || r.ptr != f[k].data() + f[k].size())
          throw std::runtime_error(results_csv + ": row " + std::to_string(row) + ", column " + col.csv_name + ": \"" + f[k] +
                                   "\" is not a number");
      }
      col.numbers.push_back(v);
    }
  }
  if (in.truncated()) throw std::runtime_error(results_csv + ": its last row is cut short");

  const std::string tmp = path + ".tmp";
  {
    const CampaignSpec& s = c.spec();
    codec::MatWriter mat(tmp, "MATLAB 5.0 MAT-file, written by hstsim " + std::string(kVersion) + ": campaign results", version);
    std::vector<codec::MatField> units, descriptions;
    std::vector<std::string> csv_names, mat_names;
    for (const Column& col : cols) {
      if (col.numeric) mat.doubles(col.mat_name, col.numbers);
      else mat.texts(col.mat_name, col.texts);
      units.push_back({col.mat_name, col.unit});
      descriptions.push_back({col.mat_name, col.description});
      csv_names.push_back(col.csv_name);
      mat_names.push_back(col.mat_name);
    }
    mat.structure("units", units);
    mat.structure("description", descriptions);
    mat.structure("metadata", {{"scenario", s.scenario.value("name", std::string())},
                               {"scenario_source", s.scenario_source},
                               {"samples", static_cast<double>(c.total())},
                               {"seed", std::to_string(s.seed)},
                               {"rank_by", s.rank_by},
                               {"rows", static_cast<double>(row)},
                               {"hstsim_version", std::string(kVersion)},
                               {"source", std::string("results.csv")},
                               {"columns", csv_names},
                               {"variables", mat_names}});
    mat.close();
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot write " + path + ": " + ec.message());
}

}  // namespace hstsim::study
