#include "server/codec/line_codec.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "engine/core/line_rules.hpp"
#include "server/codec/line_csv.hpp"
#include "server/codec/text_file.hpp"

namespace hstsim::codec {

using nlohmann::json;

namespace line_units {

double file_value(double engine_value, double guess, double (*to_engine)(double)) {
  if (to_engine(guess) == engine_value) return guess;
  double up = guess, down = guess;
  for (int i = 0; i < 16; ++i) {
    up = std::nextafter(up, INFINITY);
    if (to_engine(up) == engine_value) return up;
    down = std::nextafter(down, -INFINITY);
    if (to_engine(down) == engine_value) return down;
  }
  return guess;
}

}  // namespace line_units

namespace {

using namespace line_units;

std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// A value of field `f` as a message quotes it, in the file's unit ("7 km", "250 km/h").
std::string quoted(const SectionFileField& f, double v) { return shortest(file_value(f, v)) + " " + f.unit; }

/// "row 14" for a CSV row, or the JSON path of the row.
std::string row_name(const LineRows& rows, const std::string& row) {
  if (!rows.csv) return row;
  const std::size_t colon = row.rfind(':');
  return "row " + row.substr(colon + 1);
}

/// The fields of `fields` that `r` gives, read into `s`; `second`: whether it gave a member's
/// second form (curvature_per_m), which its messages then name.
template <class S>
void read_fields(ObjectReader& r, std::span<const LineFileField<S>> fields, S& s, bool* second = nullptr) {
  std::optional<double> first_form;
  for (const LineFileField<S>& f : fields) {
    if (f.text) {
      s.*f.text = f.required ? r.required_string(f.key) : r.string(f.key, s.*f.text);
    } else if (f.flag) {
      s.*f.flag = r.boolean(f.key, s.*f.flag);
    } else if (f.other && !f.second_form) {
      first_form = r.optional_number(f.key);  // judged with the second form, next
    } else if (f.other) {
      const std::optional<double> given = r.optional_number(f.key);
      const LineFileField<S>& first = *field_by_key(fields, f.other);
      if (second) *second = given.has_value();
      if (first_form && given) {
        r.fail(f.key, std::string("give ") + first.key + " or " + f.key + ", not both");
      } else if (first_form) {
        if (first.range == LineRange::radius && !(*first_form > 0))
          r.fail(first.key, "must be > 0 (leave it out, or null, for straight track)");
        else
          s.*f.number = engine_value(first, *first_form);
      } else if (given) {
        s.*f.number = engine_value(f, *given);  // the line's rules judge it (check_line_rows)
      }
    } else if (f.required) {
      s.*f.number = engine_value(f, r.required_number(f.key));
    } else if (const double w = r.number(f.key, NAN); !std::isnan(w)) {
      s.*f.number = engine_value(f, w);
    }
  }
}

/// A section or a station read by its field list (read_fields).
template <class S>
S row_from_json(const json& j, const std::string& path, ErrorList* errors, std::span<const LineFileField<S>> fields,
                bool* second = nullptr) {
  ObjectReader r(j, path, errors);
  S s;
  read_fields(r, fields, s, second);
  r.finish();
  return s;
}

/// A line, its driving, a section or a station in its file units, every field explicit: a member
/// given in two forms by its first unless that does not give it back exactly (null for the
/// struct's default).
template <class S>
json row_to_json(std::span<const LineFileField<S>> fields, const S& s) {
  static const S kDefaults{};
  json j = json::object();
  for (const LineFileField<S>& f : fields) {
    if (f.text) {
      j[f.key] = s.*f.text;
    } else if (f.flag) {
      j[f.key] = s.*f.flag;
    } else if (f.second_form) {
      continue;  // written with the first
    } else if (const double v = s.*f.number; f.other && v == kDefaults.*f.number) {
      j[f.key] = nullptr;
    } else if (const double w = file_value(f, v); f.other && engine_value(f, w) != v) {
      const LineFileField<S>& second = *field_by_key(fields, f.other);
      j[second.key] = file_value(second, v);
    } else {
      j[f.key] = w;
    }
  }
  return j;
}

/// The elements of the array at `key` (required), each read by `read`; their paths in `where`.
template <class T, class F>
void read_rows(ObjectReader& r, const char* key, std::vector<T>& out, std::vector<std::string>& where, F&& read) {
  const json* a = r.get(key);
  if (!a) {
    r.fail(key, "is required");
    return;
  }
  if (!a->is_array()) {
    r.fail(key, std::string("expected an array, got ") + type_name(*a));
    return;
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    where.push_back(index_path(r.path(key), i));
    out.push_back(read((*a)[i], where.back(), r.errors()));
  }
}

}  // namespace

std::string LineRows::at(const std::string& row, const std::string& field) const {
  return csv ? row + ": " + field : join_path(row, field);
}

namespace {

/// The engine's line rules named by the file's rows and columns, in its units (km, km/h).
class FileNaming final : public LineNaming {
 public:
  explicit FileNaming(const LineRows& rows) : rows_(rows) {}
  std::string section(std::size_t i, const SectionFileField& f) const override {
    const char* key = f.key;
    if (f.other && f.second_form != (i < rows_.second_form.size() && rows_.second_form[i])) key = f.other;
    return rows_.at(rows_.sections[i], key);
  }
  std::string station(std::size_t i, const StationFileField& f) const override { return rows_.at(rows_.stations[i], f.key); }
  std::string line(const LineFileField<LineSpec>& f) const override { return rows_.at(rows_.whole, f.key); }
  std::string driving(const LineFileField<DrivingSpec>& f) const override { return rows_.at(rows_.whole, driving_path(f.key)); }
  std::string line(LineField f) const override { return rows_.at(rows_.whole, f == LineField::sections ? kSectionsKey : kStationsKey); }
  std::string field_name(const SectionFileField& f) const override { return f.key; }
  std::string section_row(std::size_t i) const override { return row_name(rows_, rows_.sections[i]); }
  std::string station_row(std::size_t i) const override { return row_name(rows_, rows_.stations[i]); }
  std::string position(double m) const override { return quoted(section_field(&LineSection::from), m); }
  std::string speed(double v) const override { return quoted(section_field(&LineSection::speed_limit), v); }

 private:
  const LineRows& rows_;
};

}  // namespace

void check_line_rows(const LineSpec& line, const LineRows& rows, ErrorList* errors) {
  for (Error& e : check_line_rules(line, FileNaming(rows))) report(errors, e.path, e.message);
}

LineSpec line_from_json(const json& j, const std::string& path, ErrorList* errors) {
  ErrorList local;
  ErrorList* errs = errors ? errors : &local;
  const std::size_t before = errs->size();
  ObjectReader r(j, path, errs);
  LineSpec line;
  LineRows rows;
  rows.whole = path;
  read_fields(r, line_own_fields(), line);
  read_rows(r, kSectionsKey, line.sections, rows.sections, [&](const json& sj, const std::string& p, ErrorList* e) {
    bool second = false;
    LineSection s = row_from_json(sj, p, e, line_section_fields(), &second);
    rows.second_form.push_back(second);
    return s;
  });
  read_rows(r, kStationsKey, line.stations, rows.stations, [](const json& sj, const std::string& p, ErrorList* e) {
    return row_from_json(sj, p, e, line_station_fields());
  });
  if (r.has(kDrivingKey)) {
    ObjectReader d = r.object(kDrivingKey);
    read_fields(d, line_driving_fields(), line.driving);
    d.finish();
  }
  r.finish();
  // The rules judge values as read: a row that could not be read would be judged on defaults.
  if (errs->size() == before) check_line_rows(line, rows, errs);
  if (!errors && !local.empty()) throw Refusal(std::move(local));
  return line;
}

LineSpec line_from_json_text(const std::string& text, const std::string& file_name) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw Refusal(file_name, std::string("malformed JSON: ") + e.what());
  }
  ErrorList errors;
  LineSpec line = line_from_json(j, "", &errors);
  if (errors.empty()) return line;
  for (Error& e : errors) e.path = e.path.empty() ? file_name : file_name + ": " + e.path;
  throw Refusal(std::move(errors));
}

json line_to_json(const LineSpec& line) {
  json sections = json::array();
  for (const LineSection& s : line.sections) sections.push_back(row_to_json(line_section_fields(), s));
  json stations = json::array();
  for (const LineStation& st : line.stations) stations.push_back(row_to_json(line_station_fields(), st));
  json j = row_to_json(line_own_fields(), line);
  j[kSectionsKey] = std::move(sections);
  j[kStationsKey] = std::move(stations);
  j[kDrivingKey] = row_to_json(line_driving_fields(), line.driving);
  return j;
}

namespace {

bool ends_with(const std::string& s, const char* tail) {
  const std::size_t n = std::char_traits<char>::length(tail);
  return s.size() >= n && s.compare(s.size() - n, n, tail) == 0;
}

}  // namespace

LineSpec load_line_file(const std::string& file, const std::string& shown) {
  const bool is_csv = ends_with(file, ".csv"), is_json = ends_with(file, ".json");
  if (!is_csv && !is_json) throw Refusal(shown, "a line file is .json or .csv");
  std::string text;
  try {
    text = read_text_file(file);
  } catch (const ReadError& e) {
    throw Refusal(shown, "cannot be read: " + e.reason());  // e.what() would name the file again
  }
  if (text.size() > 16 * 1024 * 1024) throw Refusal(shown, "line file larger than 16 MiB");
  return is_csv ? line_from_csv_text(text, shown) : line_from_json_text(text, shown);
}

LineResolver lines_beside(const std::string& scenario_file) {
  const std::filesystem::path dir = std::filesystem::path(scenario_file).parent_path();
  return [dir](const std::string& name) {
    const std::filesystem::path p = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : dir / name;
    return load_line_file(p.string(), p.lexically_normal().string());
  };
}

LineResolver lines_in_directory(const std::string& dir) {
  return [dir](const std::string& name) {
    if (name.empty() || name.find_first_of("/\\") != std::string::npos || name.front() == '.')
      throw Refusal("", "\"" + name + "\": a line is named by its file name in the server's lines directory (GET /api/lines), "
                            "without a directory");
    const std::vector<std::string> names = line_file_names(dir);
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw Refusal("", "unknown line \"" + name + "\" (" + (names.empty() ? "the server has no lines" : join_names(names)) + ")");
    return load_line_file((std::filesystem::path(dir) / name).string(), name);
  };
}

void inline_line(json& scenario, const LineResolver& lines) {
  if (!scenario.is_object() || !scenario.contains("line") || !scenario["line"].is_string() || !lines) return;
  try {
    scenario["line"] = line_to_json(lines(scenario["line"].get<std::string>()));
  } catch (const Refusal& e) {
    std::vector<Error> errors;
    for (const Error& err : e.errors()) errors.push_back({err.kind, "line", to_string(err)});
    throw Refusal(std::move(errors));
  }
}

void replace_line(json& scenario, const LineSpec& line) {
  if (!scenario.is_object()) return;  // the scenario's reader names it
  scenario["line"] = line_to_json(line);
  scenario.erase("reference");
  scenario.erase("duration");
  if (scenario.contains("modes") && scenario["modes"].is_array() && !scenario["modes"].empty()) {
    json base = scenario["modes"][0];
    if (base.is_object()) {
      base.erase("from");
      base.erase("at_position");
      base.erase("ramp");
    }
    scenario["modes"] = json::array({base});
  }
}

std::vector<std::string> line_file_names(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string n = entry.path().filename().string();
    // Scenarios that drive a line sit beside it as *.scenario.json: they are not lines.
    if (entry.is_regular_file(ec) && n.front() != '.' && (ends_with(n, ".json") || ends_with(n, ".csv")) &&
        !ends_with(n, ".scenario.json"))
      names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace hstsim::codec
