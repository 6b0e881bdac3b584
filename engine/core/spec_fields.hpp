#pragma once
// The settings of the scenario's sections, each listed once with its key, unit and range: the
// run's grid, the flat sections (train, initial, limits, the reference's start), the elements of
// its arrays (a reference transition, a mode, a disturbance piece, a fault), an effort curve and
// its points, and each kind of a signal's terms. The lists drive the codec's reader and
// writer, the scenario's validation (its paths and messages) and the check of
// server/INTERFACES.md's tables; the default of each is the struct's own (scenario.hpp). What a
// list does not hold is a relation between fields or elements (modes in order, a fault's motor
// among the train's), which validation checks by name. The controller's settings have their list
// in gain_rules.hpp.

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <span>
#include <string>

#include "engine/core/field_checker.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim {

/// What values a setting may take. Each has one message for what breaks it and one rule text
/// for documents.
enum class FieldRange {
  finite,                // any finite number
  positive,              // > 0
  non_negative,          // >= 0
  positive_or_none,      // > 0, or +infinity (null in a file): no limit
  non_negative_or_none,  // >= 0, or unset (null in a file): none known
  fraction_open,         // in (0, 1]
  fraction_closed,       // in [0, 1]
  share,                 // within [0, 1]: a fraction delivered
  angle_deg,             // within (-90, 90) degrees
  motor_count,           // a whole number within 1..kMaxMotors
  train_motor,           // one of the train's motors, 1..train.motors (check_fields' `motors`)
  assigned_id,           // >= 1, or 0: the next free one (take_fault_id)
  after_start,           // the end of an interval: > its start (SpecField::after), +infinity (null): open
};

inline constexpr int kMaxMotors = 1024;

/// One setting of a section S: a double, an int or an optional double member (exactly one is
/// set). The other members say how a file gives it.
template <class S>
struct SpecField {
  const char* key;   // "mass"
  const char* unit;  // SI; "" for a pure number
  FieldRange range;
  double S::*number = nullptr;
  int S::*integer = nullptr;
  std::optional<double> S::*optional = nullptr;  // unset: absent or null in a file
  bool required = false;                         // a file must give it
  const char* after = nullptr;                   // after_start: the key of the interval's start
  /// Whether the field is in force for this value of S (written, checked); null: always.
  bool (*applies)(const S&) = nullptr;

  bool in_force(const S& s) const { return (!applies || applies(s)) && (!optional || (s.*optional).has_value()); }
  /// The value (NaN for an unset optional).
  double value(const S& s) const {
    if (number) return s.*number;
    if (integer) return static_cast<double>(s.*integer);
    return (s.*optional).value_or(std::numeric_limits<double>::quiet_NaN());
  }
  /// Whether a file may hold null for it read as +infinity.
  bool nullable() const { return range == FieldRange::positive_or_none || range == FieldRange::after_start; }
  /// Whether a file may hold null for it at all (+infinity, or unset).
  bool null_allowed() const { return nullable() || optional; }
};

/// The run's length and grid: duration, dt, output_every (their relations: check_grid).
std::span<const SpecField<Scenario>> grid_fields();
std::span<const SpecField<TrainSpec>> train_fields();
/// An effort curve's parameters, max_force and power (its table: effort_point_fields).
std::span<const SpecField<EffortCurve>> effort_curve_fields();
/// A point of an effort curve's table: v, force, each required.
std::span<const SpecField<EffortPoint>> effort_point_fields();
/// The reference's own numbers: x0 (its transitions: transition_fields).
std::span<const SpecField<ReferenceSpec>> reference_fields();
std::span<const SpecField<InitialSpec>> initial_fields();
std::span<const SpecField<LimitsSpec>> limits_fields();
/// A transition of the reference: t0, t1, v0, v1, each required.
std::span<const SpecField<ReferenceTransition>> transition_fields();
/// A mode's start, by time (from) or by position (at_position): one or the other, checked
/// against the modes before it (check_modes) and read as one (the codec).
std::span<const SpecField<ModeSpec>> mode_start_fields();
/// A mode's coefficients: mass, a, b, c, theta_deg, D.
std::span<const SpecField<ModeSpec>> mode_fields();
/// The keys of a mode's `ramp` object, by RampedParam.
inline constexpr const char* kRampKeys[kRampedParams] = {"a", "b", "c", "theta", "D"};
/// The keys of the sections' members that are not one number (an effort curve, an array of
/// objects, an object, a signal, a flag), each written once: the codec reads and writes them and
/// validation reports under these, and the check of server/INTERFACES.md finds a row for each
/// of a section's list below and no other such row in its table.
namespace member_key {
inline constexpr const char* traction = "traction";        // the train's effort curves
inline constexpr const char* braking = "braking";
inline constexpr const char* table = "table";              // an effort curve's points (effort_point_fields)
inline constexpr const char* transitions = "transitions";  // the reference's (transition_fields)
inline constexpr const char* ramp = "ramp";                // a mode's, of kRampKeys
inline constexpr const char* signal = "signal";            // a disturbance piece's
inline constexpr const char* force = "force";              // a fault's kinds besides effectiveness
inline constexpr const char* lock_in_place = "lock_in_place";
inline constexpr const char* unparam = "unparam";          // a fault's unparameterisable term
inline constexpr const char* delta_b = "delta_b";          // the uncertainty's signals
inline constexpr const char* delta_c = "delta_c";
// The top level's members besides its grid (grid_fields): its texts and its sections.
inline constexpr const char* name = "name";
inline constexpr const char* description = "description";
inline constexpr const char* train = "train";
inline constexpr const char* reference = "reference";
inline constexpr const char* modes = "modes";
inline constexpr const char* disturbance = "disturbance";
inline constexpr const char* faults = "faults";
inline constexpr const char* uncertainty = "uncertainty";
inline constexpr const char* initial = "initial";
inline constexpr const char* controller = "controller";
inline constexpr const char* schedule = "schedule";
inline constexpr const char* limits = "limits";
inline constexpr const char* compare = "compare";  // read by the runs of a comparison only
inline constexpr const char* line = "line";
// The controller's members besides its own numbers (the gain table's, and period).
inline constexpr const char* kind = "kind";
inline constexpr const char* gains = "gains";
inline constexpr const char* basis = "basis";
inline constexpr const char* failure_compensation = "failure_compensation";
inline constexpr const char* unknown_disturbance_bounds = "unknown_disturbance_bounds";
inline constexpr const char* nonlinear_damping = "nonlinear_damping";
inline constexpr const char* switching = "switching";
inline constexpr const char* paper_signs = "paper_signs";
inline constexpr const char* sampling = "sampling";
inline constexpr const char* bounds = "bounds";
inline constexpr const char* projection = "projection";
inline constexpr const char* anti_windup = "anti_windup";
inline constexpr const char* pid = "pid";
inline constexpr const char* plugin = "plugin";
}  // namespace member_key

inline constexpr const char* kTrainMembers[] = {member_key::traction, member_key::braking};
inline constexpr const char* kEffortCurveMembers[] = {member_key::table};
inline constexpr const char* kReferenceMembers[] = {member_key::transitions};
inline constexpr const char* kModeMembers[] = {member_key::ramp};
inline constexpr const char* kDisturbanceMembers[] = {member_key::signal};
inline constexpr const char* kFaultMembers[] = {member_key::force, member_key::lock_in_place, member_key::unparam};
inline constexpr const char* kUncertaintyMembers[] = {member_key::delta_b, member_key::delta_c};
inline constexpr const char* kTopLevelMembers[] = {
    member_key::name,        member_key::description, member_key::train,      member_key::reference,
    member_key::modes,       member_key::disturbance, member_key::faults,     member_key::uncertainty,
    member_key::initial,     member_key::controller,  member_key::schedule,   member_key::limits,
    member_key::compare,     member_key::line};
inline constexpr const char* kControllerMembers[] = {
    member_key::kind,        member_key::gains,       member_key::basis,       member_key::failure_compensation,
    member_key::unknown_disturbance_bounds,           member_key::nonlinear_damping,
    member_key::switching,   member_key::paper_signs, member_key::sampling,    member_key::bounds,
    member_key::projection,  member_key::anti_windup, member_key::pid,         member_key::plugin};

/// The controller's `projection`: rho_min, rho_max, rho_knu_min, rho_knu_max, each max null for
/// none. The codec reads and writes them from this list; their relation (0 <= min < max) is
/// check_controller's, in its own words.
std::span<const SpecField<ProjectionSpec>> projection_fields();
std::span<const SpecField<DisturbanceSpec>> disturbance_fields();
/// A fault's numbers; its force and unparam are signals, its kind the one of force,
/// effectiveness, lock_in_place given.
std::span<const SpecField<FaultSpec>> fault_fields();

/// One kind of a signal's terms: its key ("sine") and its numbers. A term is an object of one
/// key, the kind's; its value is an object of the kind's fields, or for a `bare` kind (const) the
/// value of its one field, whose key is the kind's.
struct SignalTermShape {
  SignalTerm::Kind kind;
  const char* key;
  std::span<const SpecField<SignalTerm>> fields;
  bool bare = false;
};
/// The kinds of terms: const, sine, exp_rise.
std::span<const SignalTermShape> signal_term_shapes();
/// The shape of a term's kind.
const SignalTermShape& signal_term_shape(SignalTerm::Kind kind);

/// What is wrong with `v` for `range`, as validation reports it ("must be > 0"); nullopt: within.
/// after_start and train_motor need more than the value: check_fields judges them.
std::optional<std::string> range_violation(FieldRange range, double v);

/// The rule as the reference tables state it: "> 0", "in (0, 1]", "1..1024", "> `from`".
std::string range_rule(FieldRange range, const char* after = nullptr);

/// The key where it is written: an interval's start and end are renamed by `keys` (a fault
/// command's "at"/"until"), every other key is itself.
inline const char* renamed(const char* key, FaultKeys keys) {
  if (std::strcmp(key, "from") == 0) return keys.from;
  if (std::strcmp(key, "to") == 0) return keys.to;
  return key;
}

/// Every field of `fields` in force in `s` checked, errors at "WHERE.key" ("key" for an empty
/// `where`); true when none failed. `motors`: the train's, for a train_motor field.
template <class S>
bool check_fields(FieldChecker& ck, const std::string& where, std::span<const SpecField<S>> fields, const S& s,
                  FaultKeys keys = {"from", "to"}, int motors = 0) {
  const std::size_t before = ck.errors.size();
  for (const SpecField<S>& f : fields) {
    if (!f.in_force(s)) continue;
    const double v = f.value(s);
    std::optional<std::string> e;
    if (f.range == FieldRange::after_start) {
      double start = 0.0;
      for (const SpecField<S>& g : fields)
        if (std::strcmp(g.key, f.after) == 0) start = g.value(s);
      if (std::isnan(v) || v == -kInf) e = "must be a number or null";
      else if (!(v > start)) e = std::string("must be greater than ") + renamed(f.after, keys);
    } else if (f.range == FieldRange::train_motor) {
      if (v < 1 || v > motors) e = "motor " + format_number(v) + " out of range 1.." + std::to_string(motors);
    } else {
      e = range_violation(f.range, v);
    }
    if (e) ck.fail(join_path(where, renamed(f.key, keys)), std::move(*e));
  }
  return ck.errors.size() == before;
}

}  // namespace hstsim
