#include "engine/core/line.hpp"

#include <cmath>
#include <string>

#include "engine/core/field_checker.hpp"

namespace hstsim {

namespace {

/// At most this many sections in a line (1000 km in 100 m pieces). Each run of equal track is a
/// mode, and a run visits every mode's start: ModeRegions scans the list at each, so the cost
/// grows with the square of the modes (10,000: about 1e8 comparisons per run).
constexpr std::size_t kMaxSections = 10000;

std::string num(double v) { return format_number(v); }

void check_driving(FieldChecker& ck, const DrivingSpec& d) {
  ck.positive("line.driving.max_acceleration", d.max_acceleration);
  ck.positive("line.driving.max_deceleration", d.max_deceleration);
  ck.positive("line.driving.max_jerk", d.max_jerk);
  ck.non_negative("line.driving.speed_margin", d.speed_margin);
}

void check_sections(FieldChecker& ck, const LineSpec& line) {
  const std::vector<LineSection>& s = line.sections;
  if (s.empty()) ck.fail("line.sections", "must hold at least one section");
  if (s.size() > kMaxSections) ck.fail("line.sections", "must hold at most " + std::to_string(kMaxSections) + " sections");
  const double margin = line.driving.speed_margin;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const LineSection& sec = s[i];
    const std::string p = index_path("line.sections", i);
    const bool f0 = ck.finite(p + ".from", sec.from), f1 = ck.finite(p + ".to", sec.to);
    if (f0 && f1 && !(sec.to > sec.from)) ck.fail(p + ".to", "must be > from (" + num(sec.from) + " m)");
    if (f0 && i > 0 && std::isfinite(s[i - 1].to) && sec.from != s[i - 1].to)
      ck.fail(p + ".from", "must equal the previous section's to (" + num(s[i - 1].to) +
                               " m): sections are contiguous and sorted");
    if (ck.finite(p + ".gradient_permille", sec.gradient_permille) && std::abs(sec.gradient_permille) > 1000.0)
      ck.fail(p + ".gradient_permille", "must be within [-1000, 1000] per mille");
    if (ck.finite(p + ".curvature", sec.curvature) && std::abs(sec.curvature) > 1.0)
      ck.fail(p + ".curvature", "must be within [-1, 1] 1/m (a radius of at least 1 m)");
    if (ck.finite(p + ".speed_limit", sec.speed_limit)) {
      if (!(sec.speed_limit > 0.0)) {
        ck.fail(p + ".speed_limit", "must be > 0");
      } else if (std::isfinite(margin) && !(sec.speed_limit > margin)) {
        ck.fail(p + ".speed_limit", "must be greater than line.driving.speed_margin (" + num(margin) + " m/s)");
      }
    }
  }
}

void check_stations(FieldChecker& ck, const LineSpec& line) {
  const std::vector<LineStation>& st = line.stations;
  if (st.size() < 2) ck.fail("line.stations", "must hold at least two stations (origin and terminus)");
  const bool ends_known = !line.sections.empty() && std::isfinite(line.sections.front().from) &&
                          std::isfinite(line.sections.back().to);
  for (std::size_t i = 0; i < st.size(); ++i) {
    const std::string p = index_path("line.stations", i);
    if (ck.finite(p + ".position", st[i].position)) {
      if (ends_known && (st[i].position < line.sections.front().from || st[i].position > line.sections.back().to))
        ck.fail(p + ".position", "must lie on the line, within [" + num(line.sections.front().from) + ", " +
                                     num(line.sections.back().to) + "] m");
      if (i > 0 && std::isfinite(st[i - 1].position) && !(st[i].position > st[i - 1].position))
        ck.fail(p + ".position", "must be greater than the previous station's (" + num(st[i - 1].position) +
                                     " m): stations are sorted along the line");
    }
    ck.non_negative(p + ".dwell", st[i].dwell);
  }
}

void check_base(FieldChecker& ck, const LineSpec& line) {
  ck.positive("line.tunnel_drag_factor", line.tunnel_drag_factor);
  const ModeSpec& m = line.base;
  ck.non_negative("line.base.mass", m.mass);
  ck.finite("line.base.a", m.a);
  ck.finite("line.base.b", m.b);
  ck.finite("line.base.c", m.c);
}

/// The track of a section as the modes see it: what decides whether two sections are one run.
struct Track {
  double theta_deg, D, c;
  bool operator==(const Track&) const = default;
};

Track track_of(const LineSpec& line, const LineSection& s) {
  return {gradient_theta_deg(s.gradient_permille), curvature_degree(s.curvature),
          s.tunnel ? line.base.c * line.tunnel_drag_factor : line.base.c};
}

/// Whether a parameter going from `before` to `after` at a run's start ramps in: the indicator
/// rises from 0 (Psi of (6) multiplies the new value), which is the track itself when entering
/// from 0 and off by at most |before| otherwise; a step is off by at most |after - before| over
/// the train's length. The one closer to the track is taken.
bool ramps_in(double before, double after) { return after != 0.0 && std::abs(before) < std::abs(after - before); }

}  // namespace

std::vector<Error> check_line(const LineSpec& line) {
  FieldChecker ck;
  check_driving(ck, line.driving);
  check_sections(ck, line);
  check_stations(ck, line);
  check_base(ck, line);
  return ck.errors;
}

std::vector<ModeSpec> line_modes(const LineSpec& line, const TrainSpec& train) {
  const std::vector<LineSection>& s = line.sections;
  // Runs of sections with the same track: [start, end) indices.
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (i == 0 || !(track_of(line, s[i]) == track_of(line, s[i - 1]))) starts.push_back(i);
  std::vector<ModeSpec> modes;
  for (std::size_t r = 0; r < starts.size(); ++r) {
    const LineSection& first = s[starts[r]];
    const double run_end = r + 1 < starts.size() ? s[starts[r + 1]].from : s.back().to;
    const Track tk = track_of(line, first);
    ModeSpec m;
    m.mass = line.base.mass;
    m.a = line.base.a;
    m.b = line.base.b;
    m.c = tk.c;
    m.theta_deg = tk.theta_deg;
    m.D = tk.D;
    if (r > 0) {
      m.at_position = first.from;
      const ModeSpec& prev = modes.back();
      const double ramp = std::min(train.length, run_end - first.from);
      // theta enters through vartheta = sin(theta), the quantity the indicator multiplies.
      if (ramps_in(mode_vartheta(prev), mode_vartheta(m))) m.ramp[static_cast<int>(RampedParam::theta)] = ramp;
      if (ramps_in(prev.D, m.D)) m.ramp[static_cast<int>(RampedParam::D)] = ramp;
      if (ramps_in(prev.c, m.c)) m.ramp[static_cast<int>(RampedParam::c)] = ramp;
    }
    modes.push_back(m);
  }
  return modes;
}

LineExpansion expand_line(const LineSpec& line, const TrainSpec& train) {
  std::vector<Error> errors = check_line(line);
  if (!(std::isfinite(train.length) && train.length > 0.0))
    errors.push_back({ErrorKind::invalid, "train.length", "must be > 0"});
  if (!errors.empty()) throw ScenarioError(std::move(errors));
  LineExpansion e;
  e.modes = line_modes(line, train);
  PlannedReference plan = plan_reference(head_speed_caps(line, train.length), line.stations, line.driving);
  e.reference = std::move(plan.reference);
  e.station_arrivals = std::move(plan.arrivals);
  e.station_departures = std::move(plan.departures);
  e.arrival_time = e.station_arrivals.back();
  return e;
}

void apply_line(Scenario& scenario, bool duration_given) {
  if (!scenario.line) return;
  LineExpansion e = expand_line(*scenario.line, scenario.train);
  scenario.modes = std::move(e.modes);
  scenario.reference = std::move(e.reference);
  scenario.initial.x = scenario.reference.x0;
  if (!duration_given) scenario.duration = e.arrival_time + 60.0;
}

}  // namespace hstsim
