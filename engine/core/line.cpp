#include "engine/core/line.hpp"

#include <cmath>
#include <string>

#include "engine/core/field_checker.hpp"
#include "engine/core/line_rules.hpp"

namespace hstsim {

namespace {

/// The train on open track, which a line takes from the scenario rather than from its file.
void check_base(FieldChecker& ck, const LineSpec& line) {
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
  ck.errors = check_line_rules(line, scenario_line_naming());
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
  if (!errors.empty()) throw Refusal(std::move(errors));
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
