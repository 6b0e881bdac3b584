#pragma once
// Line files (assets/lines/README.md) <-> hstsim::LineSpec: the track as railway engineers write
// it, in kilometres, per mille, metres of radius, km/h and seconds, converted here to the
// engine's SI units. The JSON form is read here, the CSV form in line_csv.hpp; both end in the
// same checks (check_line_rows), which name the file, the row and the field of every mistake.

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

#include "engine/core/line.hpp"
#include "engine/core/line_fields.hpp"
#include "server/codec/json_reader.hpp"

namespace hstsim::codec {

/// The file's units and the engine's: a file value w reads as to_engine(w) (line_fields.hpp).
namespace line_units {
using hstsim::km_to_m;
using hstsim::kmh_to_ms;
using hstsim::radius_to_curvature;
/// The file value nearest `guess` that reads back to exactly `engine_value`. A line's values
/// come from a file, so one exists within a few ulps of the division that undoes the
/// conversion; searched ulp by ulp, so that writing a line and reading it again is exact.
double file_value(double engine_value, double guess, double (*to_engine)(double));
/// A file value of field `f` in the engine's units, and back (exactly, as file_value above).
template <class S>
double engine_value(const LineFileField<S>& f, double w) {
  return f.to_engine ? f.to_engine(w) : w;
}
template <class S>
double file_value(const LineFileField<S>& f, double v) {
  return f.to_file ? file_value(v, f.to_file(v), f.to_engine) : v;
}
}  // namespace line_units

/// Where each section and station of a line was written, to name it in a message: a JSON path
/// ("line.sections[3]", "x.json: sections[3]") or a CSV file and line ("x.csv:14").
struct LineRows {
  std::string whole;                   // the line itself ("line", "x.csv")
  std::vector<std::string> sections;   // one per LineSpec::sections
  std::vector<std::string> stations;   // one per LineSpec::stations
  std::vector<bool> second_form;       // per section: the file gave a member's second form (curvature_per_m)
  bool csv = false;                    // "x.csv:14: field" rather than "sections[3].field"
  /// The path of `field` at a row ("x.csv:14: speed_limit_kmh", "line.sections[3].speed_limit_kmh").
  std::string at(const std::string& row, const std::string& field) const;
};

/// The engine's line rules (check_line_rules(), engine/core/line_rules.hpp) named by the file's
/// rows and columns, in its units: "x.csv:7: to_km: must be greater than from_km (7 km)".
void check_line_rows(const LineSpec& line, const LineRows& rows, ErrorList* errors);

/// The line at `path` of a JSON document ("line" in a scenario, "" for a whole file), read and
/// checked; mistakes go to `errors` (null: throw at the first) with paths under `path`.
LineSpec line_from_json(const nlohmann::json& j, const std::string& path, ErrorList* errors);
/// A line file's JSON text; every mistake is a Refusal whose paths start with `file_name`
/// ("lines/x.json: sections[3].speed_limit_kmh").
LineSpec line_from_json_text(const std::string& text, const std::string& file_name);

/// The line in its file units, every field explicit; line_from_json reads it back bit for bit
/// (each value is the file value that converts back to exactly the engine's double).
nlohmann::json line_to_json(const LineSpec& line);

/// A line file by its extension (.json or .csv), read from disk; `shown` is the name messages
/// give it (the path as the user typed it, or the name in the server's lines directory).
LineSpec load_line_file(const std::string& file, const std::string& shown);

/// How a scenario's `"line": "name"` becomes a line; throws Refusal (the file's errors).
using LineResolver = std::function<LineSpec(const std::string& name)>;
/// For hstsim run: a path relative to the scenario file's directory (`scenario_file` "" : the
/// working directory), or absolute.
LineResolver lines_beside(const std::string& scenario_file);
/// For the server: a plain file name (no directory part) of a .json or .csv line in `dir`.
LineResolver lines_in_directory(const std::string& dir);
/// A scenario object's `"line": "name"` replaced by the line itself (line_to_json), read by
/// `lines`, so that what follows (comparisons, campaigns, the run) sees one self-contained
/// scenario. Anything else is left as it is. Throws Refusal with the file's mistakes under
/// "line" ("line: lines/x.csv:14: speed_limit_kmh: must be > 0").
void inline_line(nlohmann::json& scenario, const LineResolver& lines);
/// `scenario` driven over `line` instead (hstsim run --line): the line replaces its line, modes,
/// reference and duration; its first mode, without its start, stays as the line's base mode.
void replace_line(nlohmann::json& scenario, const LineSpec& line);

/// The line files in `dir` (*.json, *.csv, but not the *.scenario.json beside them), sorted by name.
std::vector<std::string> line_file_names(const std::string& dir);

}  // namespace hstsim::codec
