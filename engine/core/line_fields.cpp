#include "engine/core/line_fields.hpp"

#include <stdexcept>

#include "engine/core/field_checker.hpp"
#include "engine/core/line_rules.hpp"

namespace hstsim {

namespace {

using Sec = LineSection;
using St = LineStation;

SectionFileField required(SectionFileField f) {
  f.required = true;
  return f;
}

// In the order the CSV's columns and the reference table list them.
const SectionFileField kSection[] = {
    required({"from_km", "km", "from", LineRange::finite, &Sec::from, nullptr, nullptr, km_to_m, m_to_km}),
    [] {
      SectionFileField f = required({"to_km", "km", "to", LineRange::after_start, &Sec::to, nullptr, nullptr, km_to_m, m_to_km});
      f.start = &Sec::from;
      return f;
    }(),
    {"gradient_permille", "per mille", "gradient_permille", LineRange::gradient, &Sec::gradient_permille},
    {"radius_m", "m", "curvature", LineRange::radius, &Sec::curvature, nullptr, nullptr, radius_to_curvature, curvature_to_radius,
     false, "curvature_per_m"},
    {"curvature_per_m", "1/m", "curvature", LineRange::curvature, &Sec::curvature, nullptr, nullptr, nullptr, nullptr, false,
     "radius_m", true},
    {"tunnel", "", "tunnel", LineRange::flag, nullptr, &Sec::tunnel},
    required({"speed_limit_kmh", "km/h", "speed_limit", LineRange::positive, &Sec::speed_limit, nullptr, nullptr, kmh_to_ms, ms_to_kmh}),
    {"name", "", "name", LineRange::text, nullptr, nullptr, &Sec::name},
};

const StationFileField kStation[] = {
    {"name", "", "name", LineRange::named, nullptr, nullptr, &St::name, nullptr, nullptr, true},
    {"position_km", "km", "position", LineRange::finite, &St::position, nullptr, nullptr, km_to_m, m_to_km, true},
    {"dwell_s", "s", "dwell", LineRange::non_negative, &St::dwell},
};

const LineFileField<LineSpec> kLine[] = {
    {"name", "", "name", LineRange::text, nullptr, nullptr, &LineSpec::name},
    {"description", "", "description", LineRange::text, nullptr, nullptr, &LineSpec::description},
    {"tunnel_drag_factor", "", "tunnel_drag_factor", LineRange::positive, &LineSpec::tunnel_drag_factor},
};

const LineFileField<DrivingSpec> kDriving[] = {
    {"max_acceleration", "m/s^2", "max_acceleration", LineRange::positive, &DrivingSpec::max_acceleration},
    {"max_deceleration", "m/s^2", "max_deceleration", LineRange::positive, &DrivingSpec::max_deceleration},
    {"max_jerk", "m/s^3", "max_jerk", LineRange::positive, &DrivingSpec::max_jerk},
    {"speed_margin_kmh", "km/h", "speed_margin", LineRange::non_negative, &DrivingSpec::speed_margin, nullptr, nullptr, kmh_to_ms,
     ms_to_kmh},
};

template <class S, class M>
const LineFileField<S>& first_giving(std::span<const LineFileField<S>> fields, M S::*member, M S::*LineFileField<S>::*slot) {
  for (const LineFileField<S>& f : fields)
    if (f.*slot == member) return f;
  throw std::runtime_error("a line field without an entry in its field list");
}

}  // namespace

std::span<const SectionFileField> line_section_fields() { return kSection; }
std::span<const StationFileField> line_station_fields() { return kStation; }
std::span<const LineFileField<LineSpec>> line_own_fields() { return kLine; }
std::span<const LineFileField<DrivingSpec>> line_driving_fields() { return kDriving; }

const SectionFileField& section_field(double LineSection::*member) {
  return first_giving(line_section_fields(), member, &SectionFileField::number);
}
const StationFileField& station_field(double LineStation::*member) {
  return first_giving(line_station_fields(), member, &StationFileField::number);
}
const StationFileField& station_field(std::string LineStation::*member) {
  return first_giving(line_station_fields(), member, &StationFileField::text);
}

std::string line_range_rule(LineRange range, const char* start) {
  switch (range) {
    case LineRange::text: return "";
    case LineRange::flag: return "";
    case LineRange::finite: return "finite";
    case LineRange::after_start: return std::string("> `") + (start ? start : "") + "`";
    case LineRange::gradient:
      return "within -" + format_number(kMaxGradientPermille) + ".." + format_number(kMaxGradientPermille);
    case LineRange::curvature: return "within 0.." + format_number(kMaxCurvature);
    case LineRange::radius: return ">= " + format_number(1.0 / kMaxCurvature);
    case LineRange::positive: return "> 0";
    case LineRange::non_negative: return ">= 0";
    case LineRange::named: return "not empty";
  }
  return "";
}

}  // namespace hstsim
