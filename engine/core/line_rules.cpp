#include "engine/core/line_rules.hpp"

#include <cmath>

#include "engine/core/field_checker.hpp"

namespace hstsim {

namespace {

/// The rules over one naming; every failed rule becomes an Error, so that all are told at once.
class Rules {
 public:
  Rules(const LineSpec& line, const LineNaming& n) : line_(line), n_(n) {}

  std::vector<Error> check() {
    sections();
    stations();
    whole();
    return std::move(ck_.errors);
  }

 private:
  void fail(const std::string& path, const std::string& message) { ck_.fail(path, message); }
  bool finite(const std::string& path, double v) { return ck_.finite(path, v); }

  /// A value of `range` at `path`; false (reported) when out of it.
  bool within(const std::string& path, LineRange range, double v) {
    if (!finite(path, v)) return false;
    switch (range) {
      case LineRange::gradient:
        if (std::abs(v) <= kMaxGradientPermille) return true;
        fail(path, "must be within -" + format_number(kMaxGradientPermille) + " .. " + format_number(kMaxGradientPermille) + " per mille");
        return false;
      case LineRange::curvature:
        if (v >= 0.0 && v <= kMaxCurvature) return true;
        fail(path, "must be within 0 .. " + format_number(kMaxCurvature) + " 1/m (a radius of at least " +
                       format_number(1.0 / kMaxCurvature) + " m)");
        return false;
      case LineRange::positive:
        if (v > 0.0) return true;
        fail(path, "must be > 0");
        return false;
      case LineRange::non_negative:
        if (v >= 0.0) return true;
        fail(path, "must be >= 0");
        return false;
      default:
        return true;
    }
  }

  void sections() {
    const std::vector<LineSection>& s = line_.sections;
    if (s.empty()) fail(n_.line(LineField::sections), "a line needs at least one section");
    if (s.size() > kMaxLineSections)
      fail(n_.line(LineField::sections), "a line holds at most " + std::to_string(kMaxLineSections) + " sections");
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (const SectionFileField& f : line_section_fields()) {
        // Flags and names take any value; a radius is judged as the curvature it gives.
        if (!f.number || f.range == LineRange::radius) continue;
        const std::string at = n_.section(i, f);
        const double v = s[i].*f.number;
        const bool ok = within(at, f.range, v);
        if (f.range != LineRange::after_start) continue;
        const double start = s[i].*f.start;
        if (!std::isfinite(start)) continue;
        if (ok && !(v > start))
          fail(at, "must be greater than " + n_.field_name(section_field(f.start)) + " (" + n_.position(start) + ")");
        if (i > 0 && std::isfinite(s[i - 1].*f.number)) contiguous(i, f);
      }
    }
  }

  /// Section i starts where section i - 1 ends (`end`: the field of a section's end).
  void contiguous(std::size_t i, const SectionFileField& end) {
    const double from = line_.sections[i].*end.start, prev = line_.sections[i - 1].*end.number;
    const std::string at = n_.section(i, section_field(end.start));
    if (from > prev)
      fail(at, "leaves a gap: the section before (" + n_.section_row(i - 1) + ") ends at " + n_.position(prev) +
                   ", this one starts at " + n_.position(from));
    else if (from < prev)
      fail(at, "overlaps the section before (" + n_.section_row(i - 1) + "), which ends at " + n_.position(prev) +
                   ": this one starts at " + n_.position(from));
  }

  void stations() {
    const std::vector<LineStation>& st = line_.stations;
    if (st.size() < 2) fail(n_.line(LineField::stations), "a line needs at least two stations (the origin and the terminus)");
    const std::vector<LineSection>& s = line_.sections;
    const bool ends_known = !s.empty() && std::isfinite(s.front().from) && std::isfinite(s.back().to);
    for (std::size_t i = 0; i < st.size(); ++i) {
      for (const StationFileField& f : line_station_fields()) {
        const std::string at = n_.station(i, f);
        if (f.text) {
          if (f.range == LineRange::named && (st[i].*f.text).empty()) fail(at, "a station needs a name");
          continue;
        }
        if (!within(at, f.range, st[i].*f.number) || f.number != &LineStation::position) continue;
        if (ends_known && !(st[i].position >= s.front().from && st[i].position <= s.back().to))
          fail(at, n_.position(st[i].position) + " is outside the line (" + n_.position(s.front().from) + " .. " +
                       n_.position(s.back().to) + ")");
        else if (i > 0 && std::isfinite(st[i - 1].position) && !(st[i].position > st[i - 1].position))
          fail(at, "stations are listed in order along the line: " + n_.position(st[i].position) + " is not beyond " +
                       st[i - 1].name + " (" + n_.station_row(i - 1) + ", " + n_.position(st[i - 1].position) + ")");
      }
    }
  }

  void whole() {
    for (const LineFileField<LineSpec>& f : line_own_fields())
      if (f.number) within(n_.line(f), f.range, line_.*f.number);
    const DrivingSpec& d = line_.driving;
    for (const LineFileField<DrivingSpec>& f : line_driving_fields()) {
      const std::string at = n_.driving(f);
      if (!within(at, f.range, d.*f.number) || f.number != &DrivingSpec::speed_margin) continue;
      for (std::size_t i = 0; i < line_.sections.size(); ++i) {
        const double limit = line_.sections[i].speed_limit;
        if (limit > 0.0 && std::isfinite(limit) && !(d.speed_margin < limit)) {
          fail(at, "must be below every speed limit (" + n_.section_row(i) + " allows " + n_.speed(limit) + ")");
          break;
        }
      }
    }
  }

  const LineSpec& line_;
  const LineNaming& n_;
  FieldChecker ck_;
};

class ScenarioNaming final : public LineNaming {
 public:
  std::string section(std::size_t i, const SectionFileField& f) const override { return section_row(i) + "." + f.name; }
  std::string station(std::size_t i, const StationFileField& f) const override { return station_row(i) + "." + f.name; }
  std::string line(const LineFileField<LineSpec>& f) const override { return std::string("line.") + f.name; }
  std::string driving(const LineFileField<DrivingSpec>& f) const override { return "line." + driving_path(f.name); }
  std::string line(LineField f) const override {
    return join_path("line", f == LineField::sections ? kSectionsKey : kStationsKey);
  }
  std::string field_name(const SectionFileField& f) const override { return f.name; }
  std::string section_row(std::size_t i) const override { return index_path(join_path("line", kSectionsKey), i); }
  std::string station_row(std::size_t i) const override { return index_path(join_path("line", kStationsKey), i); }
  std::string position(double m) const override { return format_number(m) + " m"; }
  std::string speed(double v) const override { return format_number(v) + " m/s"; }
};

}  // namespace

const LineNaming& scenario_line_naming() {
  static const ScenarioNaming naming;
  return naming;
}

std::vector<Error> check_line_rules(const LineSpec& line, const LineNaming& naming) { return Rules(line, naming).check(); }

}  // namespace hstsim
