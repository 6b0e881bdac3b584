#include "server/codec/line_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <sstream>

#define CSV_IO_NO_THREAD  // a line file is small: no reader thread
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-truncation"  // the library's own file-name copy
#include <libfccp/csv.h>
#pragma GCC diagnostic pop

#include "server/codec/csv_fields.hpp"
#include "server/codec/line_codec.hpp"

namespace hstsim::codec {

using namespace line_units;

namespace {

constexpr int kColumns = 11;
constexpr std::array<const char*, kColumns> kColumnNames = {"kind",  "from_km",         "to_km", "gradient_permille",
                                                             "radius_m", "curvature_per_m", "tunnel", "speed_limit_kmh",
                                                             "name", "position_km",     "dwell_s"};
enum Column { kind, from_km, to_km, gradient_permille, radius_m, curvature_per_m, tunnel, speed_limit_kmh, name, position_km, dwell_s };

using Reader = io::CSVReader<kColumns, io::trim_chars<' ', '\t'>, io::double_quote_escape<',', '"'>, io::throw_on_overflow,
                             io::single_and_empty_line_comment<'#'>>;

std::string known_columns() { return join_names(kColumnNames); }

/// One data row's cells and where it is, with the conversions that report by column.
struct Row {
  std::array<std::string, kColumns> cell;
  std::string where;  // "x.csv:14"
  ErrorList* errors;

  std::string path(Column c) const { return where + ": " + kColumnNames[c]; }
  void fail(Column c, const std::string& message) const { report(errors, path(c), message); }
  bool empty(Column c) const { return cell[c].empty(); }

  /// The number in a cell; empty gives `fallback` (required: reported as missing).
  double number(Column c, double fallback, bool required = false) const {
    const std::string& s = cell[c];
    if (s.empty()) {
      if (required) fail(c, "is required");
      return fallback;
    }
    double v = 0;
    const char* end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) {
      fail(c, "expected a number, got \"" + s + "\"");
      return fallback;
    }
    return v;
  }
  bool flag(Column c) const {
    const std::string& s = cell[c];
    if (s.empty() || s == "no" || s == "false" || s == "0") return false;
    if (s == "yes" || s == "true" || s == "1") return true;
    fail(c, "expected yes or no (or true/false, 1/0; empty is no), got \"" + s + "\"");
    return false;
  }
  /// A cell the row's kind does not use must be empty.
  void unused(std::initializer_list<Column> cs, const char* kind_name) const {
    for (Column c : cs)
      if (!empty(c)) fail(c, std::string("a ") + kind_name + " row leaves this column empty (got \"" + cell[c] + "\")");
  }
};

LineSection section_of(const Row& row) {
  LineSection s;
  s.from = km_to_m(row.number(from_km, 0.0, true));
  s.to = km_to_m(row.number(to_km, 0.0, true));
  s.gradient_permille = row.number(gradient_permille, 0.0);
  if (!row.empty(radius_m) && !row.empty(curvature_per_m)) {
    row.fail(curvature_per_m, "give radius_m or curvature_per_m, not both");
  } else if (!row.empty(radius_m)) {
    const double r = row.number(radius_m, 0.0);
    if (!(r > 0)) row.fail(radius_m, "must be > 0 (leave it empty for straight track)");
    else s.curvature = radius_to_curvature(r);
  } else if (!row.empty(curvature_per_m)) {
    s.curvature = row.number(curvature_per_m, 0.0);  // the line's rules judge it (check_line_rows)
  }
  s.tunnel = row.flag(tunnel);
  s.speed_limit = kmh_to_ms(row.number(speed_limit_kmh, 0.0, true));
  s.name = row.cell[name];
  row.unused({position_km, dwell_s}, "section");
  return s;
}

LineStation station_of(const Row& row) {
  LineStation st;
  st.name = row.cell[name];
  if (st.name.empty()) row.fail(name, "is required (the station's name)");
  st.position = km_to_m(row.number(position_km, 0.0, true));
  st.dwell = row.number(dwell_s, 0.0);
  row.unused({from_km, to_km, gradient_permille, radius_m, curvature_per_m, tunnel, speed_limit_kmh}, "station");
  return st;
}

/// The `# key: value` settings before the header row (free comments go after it).
void read_settings(const std::string& text, const std::string& file, LineSpec& line, ErrorList* errors) {
  std::istringstream in(text);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (n == 1 && l.rfind("\xEF\xBB\xBF", 0) == 0) l.erase(0, 3);
    const std::size_t first = l.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (l[first] != '#') break;  // the header row
    std::string body = l.substr(first + 1);
    if (body.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string where = file + ":" + std::to_string(n);
    const std::size_t colon = body.find(':');
    const auto trim = [](std::string s) {
      const std::size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    const std::string key = trim(body.substr(0, colon));
    const std::string value = colon == std::string::npos ? "" : trim(body.substr(colon + 1));
    const auto number = [&](double& out, double (*convert)(double)) {
      double v = 0;
      const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
      if (value.empty() || r.ec != std::errc() || r.ptr != value.data() + value.size() || !std::isfinite(v))
        report(errors, where + ": " + key, "expected a number, got \"" + value + "\"");
      else
        out = convert ? convert(v) : v;
    };
    if (colon == std::string::npos) {
      report(errors, where, "a comment before the header row is a setting, \"# key: value\" (free comments go after the header row)");
    } else if (key == "name") {
      line.name = value;
    } else if (key == "description") {
      line.description = value;
    } else if (key == "tunnel_drag_factor") {
      number(line.tunnel_drag_factor, nullptr);
    } else if (key == "driving.max_acceleration") {
      number(line.driving.max_acceleration, nullptr);
    } else if (key == "driving.max_deceleration") {
      number(line.driving.max_deceleration, nullptr);
    } else if (key == "driving.max_jerk") {
      number(line.driving.max_jerk, nullptr);
    } else if (key == "driving.speed_margin_kmh") {
      number(line.driving.speed_margin, kmh_to_ms);
    } else {
      report(errors, where + ": " + key,
             "unknown setting (the settings are name, description, tunnel_drag_factor, driving.max_acceleration, "
             "driving.max_deceleration, driving.max_jerk, driving.speed_margin_kmh; free comments go after the header row)");
    }
  }
}

/// What the CSV parser reports, named as the other mistakes are.
Error parser_error(const io::error::base& e, const std::string& file, unsigned line) {
  const std::string at = file + ":" + std::to_string(line);
  if (const auto* c = dynamic_cast<const io::error::extra_column_in_header*>(&e))
    return {ErrorKind::invalid, at + ": " + c->column_name, "unknown column (the columns are " + known_columns() + ")"};
  if (const auto* c = dynamic_cast<const io::error::duplicated_column_in_header*>(&e))
    return {ErrorKind::invalid, at + ": " + c->column_name, "the column appears twice in the header row"};
  if (dynamic_cast<const io::error::header_missing*>(&e)) return {ErrorKind::invalid, file, "no header row (" + known_columns() + ")"};
  if (dynamic_cast<const io::error::too_few_columns*>(&e)) return {ErrorKind::invalid, at, "the row has fewer fields than the header row"};
  if (dynamic_cast<const io::error::too_many_columns*>(&e)) return {ErrorKind::invalid, at, "the row has more fields than the header row"};
  if (dynamic_cast<const io::error::escaped_string_not_closed*>(&e)) return {ErrorKind::invalid, at, "a quoted field is not closed"};
  return {ErrorKind::invalid, at, e.what()};
}

}  // namespace

LineSpec line_from_csv_text(const std::string& text, const std::string& file_name) {
  ErrorList errors;
  LineSpec line;
  LineRows rows;
  rows.whole = file_name;
  rows.csv = true;
  read_settings(text, file_name, line, &errors);
  try {
    Reader reader(file_name, text.data(), text.data() + text.size());
    reader.read_header(io::ignore_missing_column, kColumnNames[0], kColumnNames[1], kColumnNames[2], kColumnNames[3], kColumnNames[4],
                       kColumnNames[5], kColumnNames[6], kColumnNames[7], kColumnNames[8], kColumnNames[9], kColumnNames[10]);
    const std::string header_at = file_name + ":" + std::to_string(reader.get_file_line());
    for (Column c : {kind, from_km, to_km, speed_limit_kmh, position_km})
      if (!reader.has_column(kColumnNames[c]))
        report(&errors, header_at + ": " + kColumnNames[c], "the header row lacks this column (the columns are " + known_columns() + ")");
    if (!errors.empty()) throw Refusal(std::move(errors));
    for (;;) {
      Row row{{}, "", &errors};
      auto& c = row.cell;
      try {
        if (!reader.read_row(c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9], c[10])) break;
      } catch (const io::error::base& e) {
        // A row the parser cannot split: named, and the rest still read.
        errors.push_back(parser_error(e, file_name, reader.get_file_line()));
        continue;
      }
      row.where = file_name + ":" + std::to_string(reader.get_file_line());
      if (c[kind] == "section") {
        line.sections.push_back(section_of(row));
        rows.sections.push_back(row.where);
        rows.by_curvature.push_back(!row.empty(curvature_per_m));
      } else if (c[kind] == "station") {
        line.stations.push_back(station_of(row));
        rows.stations.push_back(row.where);
      } else {
        row.fail(kind, "must be section or station, got \"" + c[kind] + "\"");
      }
    }
  } catch (const io::error::base& e) {
    errors.push_back(parser_error(e, file_name, 1));
  }
  if (errors.empty()) check_line_rows(line, rows, &errors);
  if (!errors.empty()) throw Refusal(std::move(errors));
  return line;
}

std::string line_to_csv(const LineSpec& line) {
  const nlohmann::json j = line_to_json(line);  // the file values, found once
  const auto num = [](const nlohmann::json& v) {
    if (v.is_null()) return std::string();
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v.get<double>());
    return std::string(buf, r.ptr);
  };
  std::string out;
  out += "# name: " + line.name + "\n";
  if (!line.description.empty()) out += "# description: " + line.description + "\n";
  out += "# tunnel_drag_factor: " + num(j["tunnel_drag_factor"]) + "\n";
  for (const char* k : {"max_acceleration", "max_deceleration", "max_jerk", "speed_margin_kmh"})
    out += std::string("# driving.") + k + ": " + num(j["driving"][k]) + "\n";
  for (int c = 0; c < kColumns; ++c) out += std::string(c ? "," : "") + kColumnNames[c];
  out += "\n";
  // Stations and sections in order along the line; a station at a section's start comes first.
  std::size_t st = 0;
  const auto station_row = [&](std::size_t i) {
    const nlohmann::json& s = j["stations"][i];
    out += "station,,,,,,,," + csv_field(s["name"].get<std::string>()) + "," + num(s["position_km"]) + "," + num(s["dwell_s"]) + "\n";
  };
  for (std::size_t i = 0; i < line.sections.size(); ++i) {
    while (st < line.stations.size() && line.stations[st].position <= line.sections[i].from) station_row(st++);
    const nlohmann::json& s = j["sections"][i];
    out += "section," + num(s["from_km"]) + "," + num(s["to_km"]) + "," + num(s["gradient_permille"]) + "," +
           (s.contains("radius_m") ? num(s["radius_m"]) : "") + "," + (s.contains("curvature_per_m") ? num(s["curvature_per_m"]) : "") +
           "," + (s["tunnel"].get<bool>() ? "yes" : "no") + "," + num(s["speed_limit_kmh"]) + "," +
           csv_field(s["name"].get<std::string>()) + ",,\n";
  }
  while (st < line.stations.size()) station_row(st++);
  return out;
}

}  // namespace hstsim::codec
