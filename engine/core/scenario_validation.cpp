// Semantic validation of a Scenario (server/INTERFACES.md): every rule names the field's path.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "engine/core/field_checker.hpp"
#include "engine/core/gain_rules.hpp"
#include "engine/core/line.hpp"
#include "engine/core/plugin_law.hpp"
#include "engine/core/scenario.hpp"
#include "engine/core/spec_fields.hpp"

namespace hstsim {

namespace {

std::string num(double v) { return format_number(v); }

// The shared checks, and those only a scenario has (signals).
class Checker : public FieldChecker {
 public:
  void signal(const std::string& path, const Signal& s) {
    for (std::size_t i = 0; i < s.terms.size(); ++i) {
      const SignalTerm& term = s.terms[i];
      const SignalTermShape& shape = signal_term_shape(term.kind);
      const std::string p = index_path(path, i);
      check_fields(*this, shape.bare ? p : p + "." + shape.key, shape.fields, term);
    }
  }
};

}  // namespace

std::vector<Error> check_fault(const FaultSpec& f, int motors, FaultKeys keys) {
  Checker ck;
  check_fields(ck, "", fault_fields(), f, keys, motors);
  ck.signal(member_key::force, f.force);
  ck.signal(member_key::unparam, f.unparam);
  return ck.errors;
}

namespace {

void check_grid(Checker& ck, const Scenario& sc) {
  check_fields(ck, "", grid_fields(), sc);
  if (sc.dt > 0 && sc.duration > 0 && std::isfinite(sc.dt) && std::isfinite(sc.duration)) {
    if (sc.dt > sc.duration) ck.fail("dt", "must not exceed duration");
    if (sc.duration / sc.dt > 1.0e10) ck.fail("dt", "too small for this duration (more than 1e10 steps)");
  }
  if (sc.output_every > 0 && sc.dt > 0 && sc.output_every < sc.dt) ck.fail("output_every", "must be >= dt");
  if (sc.output_every > 0 && sc.duration > 0 && sc.duration / sc.output_every > 1.0e8)
    ck.fail("output_every", "too small for this duration (more than 1e8 rows)");
}

/// At most this many points in an effort curve's table.
constexpr std::size_t kMaxEffortPoints = 256;

// An effort curve: parameters (max_force, and power above the base speed) or a table from v = 0.
void check_effort_curve(Checker& ck, const std::string& path, const EffortCurve& c) {
  check_fields(ck, path, effort_curve_fields(), c);
  if (std::isfinite(c.power) && c.max_force == kInf)
    ck.fail(path + ".max_force", "is required with power (the force below the base speed power / max_force)");
  if (c.table.empty()) return;
  if (std::isfinite(c.max_force) || std::isfinite(c.power))
    ck.fail(join_path(path, member_key::table), "give either max_force and power or a table, not both");
  if (c.table.size() < 2) ck.fail(join_path(path, member_key::table), "must hold at least 2 points");
  if (c.table.size() > kMaxEffortPoints)
    ck.fail(join_path(path, member_key::table), "must hold at most " + std::to_string(kMaxEffortPoints) + " points");
  for (std::size_t i = 0; i < c.table.size(); ++i) {
    const std::string p = index_path(join_path(path, member_key::table), i);
    const EffortPoint& pt = c.table[i];
    // The relations of a finite v first: a v that is not finite is told by its field instead.
    if (std::isfinite(pt.v)) {
      if (i == 0 && pt.v != 0.0) ck.fail(p + ".v", "the first point must be at v = 0");
      if (i > 0 && std::isfinite(c.table[i - 1].v) && !(pt.v > c.table[i - 1].v))
        ck.fail(p + ".v", "must be greater than the previous point's v");
    }
    check_fields(ck, p, effort_point_fields(), pt);
  }
}

void check_train(Checker& ck, const TrainSpec& t) {
  check_fields(ck, member_key::train, train_fields(), t);
  check_effort_curve(ck, join_path(member_key::train, member_key::traction), t.traction);
  check_effort_curve(ck, join_path(member_key::train, member_key::braking), t.braking);
}

// A line's own rules, then that the modes and the reference are what it makes (apply_line()):
// a scenario built in code that forgot it would run the paper's curve on the line's name.
void check_line_section(Checker& ck, const Scenario& sc) {
  if (!sc.line) return;
  std::vector<Error> line_errors = check_line(*sc.line);
  if (!line_errors.empty() || !(std::isfinite(sc.train.length) && sc.train.length > 0.0)) {
    for (Error& e : line_errors) ck.errors.push_back(std::move(e));
    return;
  }
  const LineExpansion e = expand_line(*sc.line, sc.train);
  if (sc.modes != e.modes) ck.fail(member_key::modes, "must be what the line makes of it (apply_line()), not given with a line");
  if (sc.reference != e.reference)
    ck.fail(member_key::reference, "must be what the line makes of it (apply_line()), not given with a line");
}

void check_reference(Checker& ck, const ReferenceSpec& ref) {
  check_fields(ck, member_key::reference, reference_fields(), ref);
  for (std::size_t i = 0; i < ref.transitions.size(); ++i) {
    const ReferenceTransition& tr = ref.transitions[i];
    const std::string p = index_path(join_path(member_key::reference, member_key::transitions), i);
    // Every field checked (each reports its own error), then the relations between them.
    if (!check_fields(ck, p, transition_fields(), tr)) continue;
    if (!(tr.t1 > tr.t0)) ck.fail(p + ".t1", "must be greater than t0");
    if (i > 0) {
      const ReferenceTransition& prev = ref.transitions[i - 1];
      if (tr.t0 < prev.t1) ck.fail(p + ".t0", "overlaps the previous transition (t0 < previous t1)");
      if (std::abs(tr.v0 - prev.v1) > 1e-9 * std::max(1.0, std::abs(prev.v1)))
        ck.fail(p + ".v0", "must equal the previous transition's v1 (the cruise speed in between)");
    }
  }
}

/// The index of the next mode after i that starts the same way (by time, or by position), or
/// modes.size().
std::size_t next_of_kind(const std::vector<ModeSpec>& modes, std::size_t i) {
  std::size_t j = i + 1;
  while (j < modes.size() && modes[j].at_position.has_value() != modes[i].at_position.has_value()) ++j;
  return j;
}

// Modes start by time (from) or by position (at_position); each kind in increasing order along
// the list, the first mode by time at 0 (engine/MODEL.md, "Modes").
void check_modes(Checker& ck, const std::vector<ModeSpec>& modes) {
  if (modes.empty()) ck.fail(member_key::modes, "must hold at least one mode");
  std::optional<std::size_t> last_time, last_position;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const ModeSpec& m = modes[i];
    const std::string p = index_path(member_key::modes, i);
    if (m.at_position) {
      if (i == 0) {
        ck.fail(p + ".at_position", "the first mode holds from the start of the run: give it from = 0, not a position");
      } else if (ck.finite(p + ".at_position", *m.at_position) && last_position &&
                 !(*m.at_position > *modes[*last_position].at_position)) {
        ck.fail(p + ".at_position", "must be increasing along the list (modes[" + std::to_string(*last_position) +
                                        "] starts at x = " + num(*modes[*last_position].at_position) + " m)");
      }
      if (m.from != 0.0) ck.fail(p + ".from", "a mode starts at a time (from) or at a position (at_position), not both");
      last_position = i;
    } else {
      ck.non_negative(p + ".from", m.from);
      if (i == 0 && m.from != 0.0) ck.fail(p + ".from", "the first mode must start at 0");
      if (i > 0 && last_time && !(m.from > modes[*last_time].from))
        ck.fail(p + ".from", "overlaps modes[" + std::to_string(*last_time) + "] (from must increase along the list)");
      last_time = i;
    }
    check_fields(ck, p, mode_fields(), m);
    for (int k = 0; k < kRampedParams; ++k) {
      const std::string rp = join_path(join_path(p, member_key::ramp), kRampKeys[k]);
      ck.non_negative(rp, m.ramp[k]);
      // In the start's unit (s or m), before the next start of the same kind.
      const std::size_t j = next_of_kind(modes, i);
      if (j < modes.size()) {
        const double room = m.at_position ? *modes[j].at_position - *m.at_position : modes[j].from - m.from;
        if (m.ramp[k] > 0.0 && m.ramp[k] > room)
          ck.fail(rp, std::string("ramp must end before the next mode starts (modes[") + std::to_string(j) + "], " +
                          (m.at_position ? "in m" : "in s") + ")");
      }
    }
  }
}

void check_disturbance(Checker& ck, const std::vector<DisturbanceSpec>& pieces) {
  std::size_t active_overlap = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const DisturbanceSpec& d = pieces[i];
    const std::string p = index_path(member_key::disturbance, i);
    check_fields(ck, p, disturbance_fields(), d);
    ck.signal(join_path(p, member_key::signal), d.signal);
    std::size_t overlapping = 0;
    for (const DisturbanceSpec& other : pieces)
      if (other.from < d.to && d.from < other.to) ++overlapping;
    active_overlap = std::max(active_overlap, overlapping);
  }
  if (active_overlap > static_cast<std::size_t>(kMaxActiveDisturbances))
    ck.fail(member_key::disturbance, "at most " + std::to_string(kMaxActiveDisturbances) + " entries may overlap in time");
}

/// The fault ids a run will give out (take_fault_id), in the order it gives them: the scenario's
/// faults, then the scheduled injections, to refuse duplicates and repairs of faults that cannot
/// exist.
class FaultIds {
 public:
  explicit FaultIds(Checker& ck) : ck_(ck) {}
  /// Reports `id` at `path` if an earlier scenario fault has it; false then.
  bool free(const std::string& path, int id) {
    auto it = owner_.find(id);
    if (it == owner_.end()) return true;
    ck_.fail(path + ".id", "fault id " + std::to_string(id) + " is already faults[" + std::to_string(it->second) + "]'s");
    return false;
  }
  /// A scenario fault takes its id: sure to exist.
  void define(const std::string& path, int requested, std::size_t index) {
    const int id = take_fault_id(requested, next_);
    if (free(path, id)) owner_.emplace(id, index);
  }
  /// A scheduled injection takes its id, if it succeeds when its time comes.
  void inject(const std::string& path, int requested) {
    if (requested > 0) free(path, requested);
    take_fault_id(requested, next_);
  }
  /// The ids that can exist so far are 1..next() - 1.
  int next() const { return next_; }

 private:
  Checker& ck_;
  int next_ = 1;
  std::map<int, std::size_t> owner_;
};

/// A fault by itself (check_fault, the rule live injections meet too); false if its id is unusable.
bool check_fault_at(Checker& ck, const std::string& path, const FaultSpec& f, int motors, FaultKeys keys) {
  for (Error& e : check_fault(f, motors, keys)) ck.errors.push_back(under(path, std::move(e)));
  return f.id >= 0;
}

void check_faults(Checker& ck, const Scenario& sc, FaultIds& ids) {
  for (std::size_t i = 0; i < sc.faults.size(); ++i) {
    const FaultSpec& f = sc.faults[i];
    const std::string p = index_path(member_key::faults, i);
    if (check_fault_at(ck, p, f, sc.train.motors, {"from", "to"})) ids.define(p, f.id, i);
    for (std::size_t j = 0; j < i; ++j) {
      const FaultSpec& g = sc.faults[j];
      if (g.motor == f.motor && g.from < f.to && f.from < g.to)
        ck.fail(p + ".from", "overlaps faults[" + std::to_string(j) + "] on the same motor");
    }
  }
}

void check_signals_and_initial(Checker& ck, const Scenario& sc) {
  ck.signal(join_path(member_key::uncertainty, member_key::delta_b), sc.uncertainty.delta_b);
  ck.signal(join_path(member_key::uncertainty, member_key::delta_c), sc.uncertainty.delta_c);
  check_fields(ck, member_key::initial, initial_fields(), sc.initial);
}

void check_controller_section(Checker& ck, const Scenario& sc) {
  const ControllerSpec& c = sc.controller;
  for (Error& e : check_controller(c, sc.train.motors)) ck.errors.push_back(under(member_key::controller, std::move(e)));
  for (Error& e : check_plugin(c, sc.train.motors, sc.dt)) ck.errors.push_back(under(member_key::controller, std::move(e)));
  for (std::size_t i = 0; i < c.basis.size(); ++i) ck.signal(index_path(join_path(member_key::controller, member_key::basis), i), c.basis[i]);
}

// Static checks only. What depends on the run's state (overlaps, repairing a fault that has
// ended) is checked when the command is applied and reported as an event. An injection that
// fails then takes no id, so the ids counted here as if all succeed bound from above those that
// can exist: a repair beyond them can never succeed.
void check_schedule(Checker& ck, const Scenario& sc, FaultIds& ids) {
  ControllerSpec gains_so_far = sc.controller;
  for (std::size_t i = 0; i < sc.schedule.size(); ++i) {
    const ScheduledCommand& s = sc.schedule[i];
    const std::string p = index_path(member_key::schedule, i);
    ck.non_negative(p + ".at", s.at);
    if (i > 0 && s.at < sc.schedule[i - 1].at) ck.fail(p + ".at", "schedule must be sorted by time");
    if (const auto* inj = std::get_if<InjectFault>(&s.command)) {
      const FaultSpec& f = inj->fault;
      if (f.from < s.at) ck.fail(p + ".at", "a fault cannot start before the command is applied");
      if (check_fault_at(ck, p, f, sc.train.motors, {"at", "until"})) ids.inject(p, f.id);
    } else if (const auto* rep = std::get_if<RepairFault>(&s.command)) {
      const int next = ids.next();
      if (rep->id < 1 || rep->id >= next)
        ck.fail(p + ".id", "no fault with id " + std::to_string(rep->id) + " can exist by then (" +
                               (next == 1 ? std::string("no fault is defined or injected before it")
                                          : "the faults and the earlier injections have ids 1.." + std::to_string(next - 1)) +
                               ")");
    } else if (const auto* g = std::get_if<GainUpdate>(&s.command)) {
      // Against the gains as the earlier entries leave them, as the run applies them.
      if (auto err = apply_gains(gains_so_far, *g)) ck.errors.push_back(under(p, std::move(*err)));
    }
  }
}

void check_limits(Checker& ck, const LimitsSpec& l) {
  check_fields(ck, member_key::limits, limits_fields(), l);
}

}  // namespace

std::vector<Error> validate(const Scenario& sc) {
  Checker ck;
  FaultIds ids(ck);
  check_grid(ck, sc);
  check_train(ck, sc.train);
  check_reference(ck, sc.reference);
  check_modes(ck, sc.modes);
  check_disturbance(ck, sc.disturbance);
  check_faults(ck, sc, ids);
  check_signals_and_initial(ck, sc);
  check_controller_section(ck, sc);
  check_schedule(ck, sc, ids);
  check_limits(ck, sc.limits);
  check_line_section(ck, sc);
  return ck.errors;
}

}  // namespace hstsim
