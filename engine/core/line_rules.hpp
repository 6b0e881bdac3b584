#pragma once
// The rules a line must keep, written once. The engine names a broken rule by its scenario path
// in SI units ("line.sections[3].to: must be greater than from (7000 m)"); a line file's reader
// names the same rule by the file's row and column in the file's units ("x.csv:7: to_km: must be
// greater than from_km (7 km)"). Both are a LineNaming over the same checks.

#include <cstddef>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/line_fields.hpp"
#include "engine/core/line_spec.hpp"

namespace hstsim {

/// At most this many sections in a line (1000 km in 100 m pieces). Each run of equal track is a
/// mode, and a run visits every mode's start: ModeRegions scans the list at each, so the cost
/// grows with the square of the modes (10,000: about 1e8 comparisons per run).
inline constexpr std::size_t kMaxLineSections = 10000;
/// per mille, either way: the steepest adhesion railways climb less than this.
inline constexpr double kMaxGradientPermille = 100.0;
/// 1/m: a radius of at least 1 m. A curve's hand does not change its resistance (curvature_degree).
inline constexpr double kMaxCurvature = 1.0;

/// The line's arrays, as a rule about a whole array names them.
enum class LineField { sections, stations };

/// How a broken rule names its place and the values it quotes.
class LineNaming {
 public:
  virtual ~LineNaming() = default;
  /// The path of a field (line_fields.hpp) of section or station `i`, of the line itself or of
  /// its driving, or of an array. A member given in two forms is named by the one the row gave.
  virtual std::string section(std::size_t i, const SectionFileField& f) const = 0;
  virtual std::string station(std::size_t i, const StationFileField& f) const = 0;
  virtual std::string line(const LineFileField<LineSpec>& f) const = 0;
  virtual std::string driving(const LineFileField<DrivingSpec>& f) const = 0;
  virtual std::string line(LineField f) const = 0;
  /// A section's field as a message about another field of its row quotes it ("from", "from_km").
  virtual std::string field_name(const SectionFileField& f) const = 0;
  /// Another row, as a message quotes it ("sections[2]", "row 5").
  virtual std::string section_row(std::size_t i) const = 0;
  virtual std::string station_row(std::size_t i) const = 0;
  /// A position along the line ("7000 m", "7 km") and a speed ("69.44444444 m/s", "250 km/h").
  virtual std::string position(double m) const = 0;
  virtual std::string speed(double m_per_s) const = 0;
};

/// The engine's naming: paths under "line." in SI units ("line.sections[3].to", "7000 m").
const LineNaming& scenario_line_naming();

/// Every rule the line breaks, named by `naming`; empty = valid. Contiguous sorted sections (a
/// gap or an overlap names both rows), to > from, at most kMaxLineSections, gradients within
/// +-kMaxGradientPermille, curvature within [0, kMaxCurvature], speed limits > 0 and above the
/// driving's speed margin; at least two named stations in order on the line, dwell >= 0; drag
/// factor and driving limits > 0, speed margin >= 0.
std::vector<Error> check_line_rules(const LineSpec& line, const LineNaming& naming);

}  // namespace hstsim
