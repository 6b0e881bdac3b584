#include "server/codec/line_csv.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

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

// The columns: `kind`, then the keys of a section's fields and those of a station's that a
// section has not (both have a `name`). The parser takes their count as a constant.
constexpr int kColumns = 11;
constexpr int kKind = 0;

std::vector<std::string> all_columns() {
  std::vector<std::string> names = {"kind"};
  for (const SectionFileField& f : line_section_fields()) names.push_back(f.key);
  for (const StationFileField& f : line_station_fields())
    if (!field_by_key(line_section_fields(), f.key)) names.push_back(f.key);
  return names;
}

const std::array<std::string, kColumns>& column_names() {
  static const std::array<std::string, kColumns> names = [] {
    const std::vector<std::string> all = all_columns();
    if (all.size() != kColumns) throw std::runtime_error("a line CSV has " + std::to_string(all.size()) + " columns, not kColumns");
    std::array<std::string, kColumns> out;
    std::copy(all.begin(), all.end(), out.begin());
    return out;
  }();
  return names;
}

int column(const char* key) {
  const auto& names = column_names();
  return static_cast<int>(std::find(names.begin(), names.end(), key) - names.begin());
}

using Reader = io::CSVReader<kColumns, io::trim_chars<' ', '\t'>, io::double_quote_escape<',', '"'>, io::throw_on_overflow,
                             io::single_and_empty_line_comment<'#'>>;

std::string known_columns() { return join_names(column_names()); }

}  // namespace

std::vector<std::string> line_csv_columns() { return all_columns(); }

std::vector<std::string> line_csv_required_columns() {
  std::vector<std::string> out = {"kind"};
  for (const SectionFileField& f : line_section_fields())
    if (f.required && f.number) out.push_back(f.key);
  for (const StationFileField& f : line_station_fields())
    if (f.required && f.number) out.push_back(f.key);
  return out;
}

namespace {

/// One data row's cells and where it is, with the conversions that report by column.
struct Row {
  std::array<std::string, kColumns> cell;
  std::string where;  // "x.csv:14"
  ErrorList* errors;

  std::string path(int c) const { return where + ": " + column_names()[c]; }
  void fail(int c, const std::string& message) const { report(errors, path(c), message); }
  bool empty(int c) const { return cell[c].empty(); }

  /// The number in a cell; empty gives `fallback` (required: reported as missing).
  double number(int c, double fallback, bool required = false) const {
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
  bool flag(int c) const {
    const std::string& s = cell[c];
    if (s.empty() || s == "no" || s == "false" || s == "0") return false;
    if (s == "yes" || s == "true" || s == "1") return true;
    fail(c, "expected yes or no (or true/false, 1/0; empty is no), got \"" + s + "\"");
    return false;
  }
};

/// A section or a station (`kind`) read from its row by its field list; `second`: whether it gave
/// a member's second form (curvature_per_m). A column its fields do not have must be empty.
template <class S>
S row_of(const Row& row, std::span<const LineFileField<S>> fields, const char* kind, bool* second = nullptr) {
  S s;
  for (const LineFileField<S>& f : fields) {
    const int c = column(f.key);
    if (f.text) {
      s.*f.text = row.cell[c];
      if (f.required && s.*f.text == "") row.fail(c, std::string("is required (the ") + kind + "'s " + f.key + ")");
    } else if (f.flag) {
      s.*f.flag = row.flag(c);
    } else if (f.other && !f.second_form) {
      continue;  // read with the second form
    } else if (f.other) {
      const LineFileField<S>& first = *field_by_key(fields, f.other);
      const int a = column(first.key);
      if (second) *second = !row.empty(c);
      if (!row.empty(a) && !row.empty(c)) {
        row.fail(c, std::string("give ") + first.key + " or " + f.key + ", not both");
      } else if (!row.empty(a)) {
        const double w = row.number(a, 0.0);
        if (first.range == LineRange::radius && !(w > 0)) row.fail(a, "must be > 0 (leave it empty for straight track)");
        else s.*f.number = engine_value(first, w);
      } else if (!row.empty(c)) {
        s.*f.number = engine_value(f, row.number(c, 0.0));  // the line's rules judge it (check_line_rows)
      }
    } else if (f.required) {
      s.*f.number = engine_value(f, row.number(c, 0.0, true));
    } else if (const double w = row.number(c, NAN); !std::isnan(w)) {
      s.*f.number = engine_value(f, w);
    }
  }
  for (int c = kKind + 1; c < kColumns; ++c)
    if (!field_by_key(fields, column_names()[c]) && !row.empty(c))
      row.fail(c, std::string("a ") + kind + " row leaves this column empty (got \"" + row.cell[c] + "\")");
  return s;
}

/// The keys of the `# key: value` settings: the line's own fields, then its driving's.
std::vector<std::string> setting_keys() {
  std::vector<std::string> keys;
  for (const LineFileField<LineSpec>& f : line_own_fields()) keys.push_back(f.key);
  for (const LineFileField<DrivingSpec>& f : line_driving_fields()) keys.push_back(driving_path(f.key));
  return keys;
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
    // The settings are the line's own fields and its driving's, by key (a text as it stands).
    const auto set = [&]<class S>(std::span<const LineFileField<S>> fields, S& s, const std::string& k) {
      const LineFileField<S>* f = field_by_key(fields, k);
      if (!f) return false;
      if (f->text) {
        s.*f->text = value;
        return true;
      }
      double v = 0;
      const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
      if (value.empty() || r.ec != std::errc() || r.ptr != value.data() + value.size() || !std::isfinite(v))
        report(errors, where + ": " + key, "expected a number, got \"" + value + "\"");
      else
        s.*f->number = engine_value(*f, v);
      return true;
    };
    const std::string driving = driving_path("");
    if (colon == std::string::npos) {
      report(errors, where, "a comment before the header row is a setting, \"# key: value\" (free comments go after the header row)");
    } else if (!set(line_own_fields(), line, key) &&
               !(key.rfind(driving, 0) == 0 && set(line_driving_fields(), line.driving, key.substr(driving.size())))) {
      report(errors, where + ": " + key,
             "unknown setting (the settings are " + join_names(setting_keys()) + "; free comments go after the header row)");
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
    const auto& names = column_names();
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      reader.read_header(io::ignore_missing_column, names[I]...);
    }(std::make_index_sequence<kColumns>());
    const std::string header_at = file_name + ":" + std::to_string(reader.get_file_line());
    for (const std::string& c : line_csv_required_columns())
      if (!reader.has_column(c))
        report(&errors, header_at + ": " + c, "the header row lacks this column (the columns are " + known_columns() + ")");
    if (!errors.empty()) throw Refusal(std::move(errors));
    for (;;) {
      Row row{{}, "", &errors};
      auto& c = row.cell;
      try {
        const bool read = [&]<std::size_t... I>(std::index_sequence<I...>) {
          return reader.read_row(c[I]...);
        }(std::make_index_sequence<kColumns>());
        if (!read) break;
      } catch (const io::error::base& e) {
        // A row the parser cannot split: named, and the rest still read.
        errors.push_back(parser_error(e, file_name, reader.get_file_line()));
        continue;
      }
      row.where = file_name + ":" + std::to_string(reader.get_file_line());
      if (c[kKind] == "section") {
        bool second = false;
        line.sections.push_back(row_of(row, line_section_fields(), "section", &second));
        rows.sections.push_back(row.where);
        rows.second_form.push_back(second);
      } else if (c[kKind] == "station") {
        line.stations.push_back(row_of(row, line_station_fields(), "station"));
        rows.stations.push_back(row.where);
      } else {
        row.fail(kKind, "must be section or station, got \"" + c[kKind] + "\"");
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
  // Each setting as its JSON value; an empty text is left out, but for the name, which heads
  // the file.
  const auto settings = [&]<class S>(std::span<const LineFileField<S>> fields, const nlohmann::json& values, const std::string& prefix) {
    for (const LineFileField<S>& f : fields) {
      const nlohmann::json& v = values[f.key];
      bool heads_file = false;
      if constexpr (std::is_same_v<S, LineSpec>) heads_file = f.text == &LineSpec::name;
      if (f.text && v.get<std::string>().empty() && !heads_file) continue;
      out += "# " + prefix + f.key + ": " + (f.text ? v.get<std::string>() : num(v)) + "\n";
    }
  };
  settings(line_own_fields(), j, "");
  settings(line_driving_fields(), j[kDrivingKey], driving_path(""));
  for (int c = 0; c < kColumns; ++c) out += (c ? "," : "") + column_names()[c];
  out += "\n";
  // A row's cells are its JSON values by column; a column it does not have is empty.
  const auto row = [&](const char* kind, const nlohmann::json& r) {
    out += kind;
    for (int c = kKind + 1; c < kColumns; ++c) {
      out += ",";
      const auto v = r.find(column_names()[c]);
      if (v == r.end() || v->is_null()) continue;
      if (v->is_boolean()) out += v->get<bool>() ? "yes" : "no";
      else if (v->is_string()) out += csv_field(v->get<std::string>());
      else out += num(*v);
    }
    out += "\n";
  };
  // Stations and sections in order along the line; a station at a section's start comes first.
  std::size_t st = 0;
  for (std::size_t i = 0; i < line.sections.size(); ++i) {
    while (st < line.stations.size() && line.stations[st].position <= line.sections[i].from) row("station", j["stations"][st++]);
    row("section", j["sections"][i]);
  }
  while (st < line.stations.size()) row("station", j["stations"][st++]);
  return out;
}

}  // namespace hstsim::codec
