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
  void positive(const std::string& path, double v) { ck_.positive(path, v); }

  void sections() {
    const std::vector<LineSection>& s = line_.sections;
    if (s.empty()) fail(n_.line(LineField::sections), "a line needs at least one section");
    if (s.size() > kMaxLineSections)
      fail(n_.line(LineField::sections), "a line holds at most " + std::to_string(kMaxLineSections) + " sections");
    for (std::size_t i = 0; i < s.size(); ++i) {
      const LineSection& sec = s[i];
      const bool from = finite(n_.section(i, SectionField::from), sec.from);
      if (finite(n_.section(i, SectionField::to), sec.to) && from && !(sec.to > sec.from))
        fail(n_.section(i, SectionField::to),
             "must be greater than " + n_.field_name(SectionField::from) + " (" + n_.position(sec.from) + ")");
      if (from && i > 0 && std::isfinite(s[i - 1].to)) contiguous(i);
      if (finite(n_.section(i, SectionField::gradient), sec.gradient_permille) &&
          !(std::abs(sec.gradient_permille) <= kMaxGradientPermille))
        fail(n_.section(i, SectionField::gradient),
             "must be within -" + format_number(kMaxGradientPermille) + " .. " + format_number(kMaxGradientPermille) + " per mille");
      if (finite(n_.section(i, SectionField::curvature), sec.curvature) && !(sec.curvature >= 0.0 && sec.curvature <= kMaxCurvature))
        fail(n_.section(i, SectionField::curvature), "must be within 0 .. " + format_number(kMaxCurvature) + " 1/m (a radius of at least " +
                                                         format_number(1.0 / kMaxCurvature) + " m)");
      positive(n_.section(i, SectionField::speed_limit), sec.speed_limit);
    }
  }

  /// Section i starts where section i - 1 ends.
  void contiguous(std::size_t i) {
    const double from = line_.sections[i].from, prev = line_.sections[i - 1].to;
    if (from > prev)
      fail(n_.section(i, SectionField::from), "leaves a gap: the section before (" + n_.section_row(i - 1) + ") ends at " +
                                                  n_.position(prev) + ", this one starts at " + n_.position(from));
    else if (from < prev)
      fail(n_.section(i, SectionField::from), "overlaps the section before (" + n_.section_row(i - 1) + "), which ends at " +
                                                  n_.position(prev) + ": this one starts at " + n_.position(from));
  }

  void stations() {
    const std::vector<LineStation>& st = line_.stations;
    if (st.size() < 2) fail(n_.line(LineField::stations), "a line needs at least two stations (the origin and the terminus)");
    const std::vector<LineSection>& s = line_.sections;
    const bool ends_known = !s.empty() && std::isfinite(s.front().from) && std::isfinite(s.back().to);
    for (std::size_t i = 0; i < st.size(); ++i) {
      if (st[i].name.empty()) fail(n_.station(i, StationField::name), "a station needs a name");
      const std::string at = n_.station(i, StationField::position);
      if (finite(at, st[i].position)) {
        if (ends_known && !(st[i].position >= s.front().from && st[i].position <= s.back().to))
          fail(at, n_.position(st[i].position) + " is outside the line (" + n_.position(s.front().from) + " .. " +
                       n_.position(s.back().to) + ")");
        else if (i > 0 && std::isfinite(st[i - 1].position) && !(st[i].position > st[i - 1].position))
          fail(at, "stations are listed in order along the line: " + n_.position(st[i].position) + " is not beyond " +
                       st[i - 1].name + " (" + n_.station_row(i - 1) + ", " + n_.position(st[i - 1].position) + ")");
      }
      const std::string dwell = n_.station(i, StationField::dwell);
      if (finite(dwell, st[i].dwell) && st[i].dwell < 0.0) fail(dwell, "must be >= 0");
    }
  }

  void whole() {
    positive(n_.line(LineField::tunnel_drag_factor), line_.tunnel_drag_factor);
    const DrivingSpec& d = line_.driving;
    positive(n_.line(LineField::max_acceleration), d.max_acceleration);
    positive(n_.line(LineField::max_deceleration), d.max_deceleration);
    positive(n_.line(LineField::max_jerk), d.max_jerk);
    const std::string margin = n_.line(LineField::speed_margin);
    if (!finite(margin, d.speed_margin)) return;
    if (d.speed_margin < 0.0) return fail(margin, "must be >= 0");
    for (std::size_t i = 0; i < line_.sections.size(); ++i) {
      const double limit = line_.sections[i].speed_limit;
      if (limit > 0.0 && std::isfinite(limit) && !(d.speed_margin < limit))
        return fail(margin, "must be below every speed limit (" + n_.section_row(i) + " allows " + n_.speed(limit) + ")");
    }
  }

  const LineSpec& line_;
  const LineNaming& n_;
  FieldChecker ck_;
};

class ScenarioNaming final : public LineNaming {
 public:
  std::string section(std::size_t i, SectionField f) const override { return section_row(i) + "." + field_name(f); }
  std::string station(std::size_t i, StationField f) const override {
    static const char* const names[] = {"name", "position", "dwell"};
    return station_row(i) + "." + names[static_cast<int>(f)];
  }
  std::string line(LineField f) const override {
    static const char* const names[] = {"sections",         "stations",         "tunnel_drag_factor",   "driving.max_acceleration",
                                        "driving.max_deceleration", "driving.max_jerk", "driving.speed_margin"};
    return std::string("line.") + names[static_cast<int>(f)];
  }
  std::string field_name(SectionField f) const override {
    static const char* const names[] = {"from", "to", "gradient_permille", "curvature", "speed_limit"};
    return names[static_cast<int>(f)];
  }
  std::string section_row(std::size_t i) const override { return index_path("line.sections", i); }
  std::string station_row(std::size_t i) const override { return index_path("line.stations", i); }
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
