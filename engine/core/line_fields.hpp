#pragma once
// The fields of a line, its sections and stations, each listed once: its key and unit in a line
// file (kilometres, km/h, metres of radius: the units of a line's documents), its name in the
// engine's SI struct (line_spec.hpp), the conversion between the two and its range. The lists
// drive the codec's JSON and CSV readers and writers (their keys, columns, settings and
// defaults), the names the line's rules give a field (line_rules.hpp) and the check of
// server/INTERFACES.md's "Lines" table; the default of each is the struct's own. What a list does
// not hold is a relation between fields or rows (contiguous sections, stations in order along the
// line, a speed margin below every limit), which the rules check by name.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "engine/core/line_spec.hpp"

namespace hstsim {

/// A line file's units in the engine's: a file value w is to_engine(w).
inline double km_to_m(double km) { return km * 1000.0; }
inline double m_to_km(double m) { return m / 1000.0; }
inline double kmh_to_ms(double kmh) { return kmh / 3.6; }
inline double ms_to_kmh(double ms) { return ms * 3.6; }
inline double radius_to_curvature(double radius) { return 1.0 / radius; }
inline double curvature_to_radius(double curvature) { return 1.0 / curvature; }

/// What values a line's field may take. Each has one message (line_rules.cpp) and one rule text
/// for documents (line_range_rule).
enum class LineRange {
  text,          // any text
  flag,          // true or false
  finite,        // any finite number
  after_start,   // the end of a section: finite and > its start
  gradient,      // per mille, within +-kMaxGradientPermille
  curvature,     // 1/m, within [0, kMaxCurvature]
  radius,        // m, > 0 and read as a curvature (radius_to_curvature), which the rules judge
  positive,      // > 0
  non_negative,  // >= 0
  named,         // a text that is not empty
};

/// One field of a line, its driving, a section or a station S: a double, a bool or a string member (exactly one is
/// set). A member may be given in two forms (a curve by radius_m or by curvature_per_m): the
/// first form is the one written when it gives back the value exactly, each names the other as
/// `other`, and a file gives at most one.
template <class S>
struct LineFileField {
  const char* key;   // "from_km": the file's
  const char* unit;  // "km": the file's; "" for a pure number, a flag or a text
  const char* name;  // "from": the engine's, as a scenario path names it ("line.sections[3].from")
  LineRange range;
  double S::*number = nullptr;
  bool S::*flag = nullptr;
  std::string S::*text = nullptr;
  double (*to_engine)(double) = nullptr;  // file -> SI; null: the same
  double (*to_file)(double) = nullptr;    // SI -> file, its inverse (up to rounding)
  bool required = false;                  // a file must give it
  const char* other = nullptr;            // the member's other form
  bool second_form = false;               // of a member of two forms, this is the second
  double S::*start = nullptr;             // after_start: the start of the interval
};

using SectionFileField = LineFileField<LineSection>;
using StationFileField = LineFileField<LineStation>;

/// A section's fields, in the order the files and the reference table list them.
std::span<const SectionFileField> line_section_fields();
/// A station's fields, in the same order.
std::span<const StationFileField> line_station_fields();
/// The line's own fields: name, description, tunnel_drag_factor.
std::span<const LineFileField<LineSpec>> line_own_fields();
/// How the train is driven (LineSpec::driving): a JSON file's object at kDrivingKey, a CSV
/// file's settings and a path's fields named "driving.KEY".
std::span<const LineFileField<DrivingSpec>> line_driving_fields();
inline constexpr const char* kDrivingKey = "driving";
/// The line's arrays of rows (line_section_fields, line_station_fields): a JSON file's keys, and
/// the rows the reference table has for them besides their fields'.
inline constexpr const char* kSectionsKey = "sections";
inline constexpr const char* kStationsKey = "stations";
inline constexpr const char* kLineMembers[] = {kSectionsKey, kStationsKey};
/// "driving.max_jerk": a driving field's key or name (`key_or_name`) as the line names it.
inline std::string driving_path(const char* key_or_name) { return std::string(kDrivingKey) + "." + key_or_name; }

/// The first field of `fields` that gives `member` (for the curvature: radius_m, its first form).
/// Throws std::runtime_error for a member no field gives: a mistake of the code.
const SectionFileField& section_field(double LineSection::*member);
const StationFileField& station_field(double LineStation::*member);
const StationFileField& station_field(std::string LineStation::*member);
/// The field of `fields` whose key is `key`; null if none.
template <class S>
const LineFileField<S>* field_by_key(std::span<const LineFileField<S>> fields, std::string_view key) {
  for (const LineFileField<S>& f : fields)
    if (key == f.key) return &f;
  return nullptr;
}

/// The rule as the reference table states it: "> 0", "within -100..100", "> `from_km`" (the
/// key of `start`, for after_start).
std::string line_range_rule(LineRange range, const char* start = nullptr);

}  // namespace hstsim
