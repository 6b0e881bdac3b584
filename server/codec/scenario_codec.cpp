#include "server/codec/scenario_codec.hpp"

#include <cmath>
#include <map>
#include <set>
#include <span>
#include <string_view>

#include "engine/core/enum_names.hpp"
#include "engine/core/gain_rules.hpp"
#include "engine/core/spec_fields.hpp"

namespace hstsim::codec {

using nlohmann::json;

namespace {

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json optional_or_null(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

/// One setting as its field list has it (spec_fields.hpp), at `key` (its own, or as a fault
/// command renames it).
template <class S>
void read_field(ObjectReader& r, const SpecField<S>& f, const char* key, S& s) {
  if (f.optional) s.*f.optional = r.optional_number(key);
  else if (f.integer) s.*f.integer = f.required ? r.required_integer(key) : r.integer(key, s.*f.integer);
  else if (f.required) s.*f.number = r.required_number(key);
  else if (f.nullable()) s.*f.number = r.number_or_inf(key, s.*f.number);
  else s.*f.number = r.number(key, s.*f.number);
}

template <class S>
void read_fields(ObjectReader& r, std::span<const SpecField<S>> fields, S& s) {
  for (const SpecField<S>& f : fields) read_field(r, f, f.key, s);
}

/// Every setting in force (null for one unset, or +infinity where null means that).
template <class S>
void write_fields(json& j, std::span<const SpecField<S>> fields, const S& s) {
  for (const SpecField<S>& f : fields) {
    if (f.applies && !f.applies(s)) continue;
    if (f.optional) j[f.key] = optional_or_null(s.*f.optional);
    else if (f.integer) j[f.key] = s.*f.integer;
    else j[f.key] = f.nullable() ? number_or_null(s.*f.number) : json(s.*f.number);
  }
}

/// An element of an array spec written from its field list.
template <class S>
json fields_to_json(std::span<const SpecField<S>> fields, const S& s) {
  json j = json::object();
  write_fields(j, fields, s);
  return j;
}

// Readers. Each takes the value at `path` and an ErrorList (null: throw at the first mistake);
// a field that cannot be read is reported and keeps its default. Defaults are the engine's
// (scenario.hpp): a field the file leaves out keeps what a default-constructed struct holds.

SignalTerm term_from_json(const json& j, const std::string& path, ErrorList* errors) {
  if (j.is_number()) return SignalTerm::constant(j.get<double>());
  ObjectReader r(j, path, errors);
  if (j.is_object() && j.size() != 1) {
    std::vector<const char*> kinds;
    for (const SignalTermShape& shape : signal_term_shapes()) kinds.push_back(shape.key);
    report(errors, path, "a signal term has exactly one of " + join_names(kinds));
    return {};
  }
  SignalTerm t;
  for (const SignalTermShape& shape : signal_term_shapes()) {
    if (!r.has(shape.key)) continue;
    t.kind = shape.kind;
    if (shape.bare) {
      read_fields(r, shape.fields, t);
    } else {
      ObjectReader s = r.object(shape.key);
      read_fields(s, shape.fields, t);
      s.finish();
    }
    break;
  }
  r.finish();  // reports an unknown term name
  return t;
}

Signal signal_at(const json& j, const std::string& path, ErrorList* errors) {
  Signal s;
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) s.terms.push_back(term_from_json(j[i], index_path(path, i), errors));
  } else if (j.is_object() || j.is_number()) {
    s.terms.push_back(term_from_json(j, path, errors));
  } else {
    report(errors, path, std::string("expected a signal (a list of terms), got ") + type_name(j));
  }
  return s;
}

/// The signal at `key`, if present.
void read_signal(ObjectReader& r, const char* key, Signal& out) {
  if (const json* v = r.get(key)) out = signal_at(*v, r.path(key), r.errors());
}

/// The array at `key`, each element read by read(value, path, index); absent: `out` unchanged.
template <class T, class F>
void read_array(ObjectReader& r, const char* key, std::vector<T>& out, F&& read) {
  const json* a = r.get(key);
  if (!a) return;
  if (!a->is_array()) {
    r.fail(key, std::string("expected an array, got ") + type_name(*a));
    return;
  }
  out.clear();
  const std::string p = r.path(key);
  for (std::size_t i = 0; i < a->size(); ++i) out.push_back(read((*a)[i], index_path(p, i), i));
}

/// An effort curve at `key`: null or absent is none; else { max_force, power } or { table }.
void read_effort_curve(ObjectReader& r, const char* key, EffortCurve& c) {
  const json* v = r.get(key);
  if (!v || v->is_null()) return;
  ObjectReader cr = r.object(key);
  read_fields(cr, effort_curve_fields(), c);
  read_array(cr, member_key::table, c.table, [&](const json& pj, const std::string& p, std::size_t) {
    ObjectReader pr(pj, p, r.errors());
    EffortPoint pt;
    read_fields(pr, effort_point_fields(), pt);
    pr.finish();
    return pt;
  });
  cr.finish();
}

json effort_curve_to_json(const EffortCurve& c) {
  if (!c.limited()) return nullptr;
  if (!c.table.empty()) {
    json t = json::array();
    for (const EffortPoint& p : c.table) t.push_back(fields_to_json(effort_point_fields(), p));
    return {{member_key::table, t}};
  }
  return fields_to_json(effort_curve_fields(), c);
}

void read_train(ObjectReader r, TrainSpec& t) {
  read_fields(r, train_fields(), t);
  read_effort_curve(r, member_key::traction, t.traction);
  read_effort_curve(r, member_key::braking, t.braking);
  r.finish();
}

void read_reference(ObjectReader r, ReferenceSpec& ref) {
  ref = ReferenceSpec{};  // given: only what it says (no transitions = a constant x0)
  read_fields(r, reference_fields(), ref);
  read_array(r, member_key::transitions, ref.transitions, [&](const json& v, const std::string& p, std::size_t) {
    ObjectReader t(v, p, r.errors());
    ReferenceTransition tr;
    read_fields(t, transition_fields(), tr);
    t.finish();
    return tr;
  });
  r.finish();
}

ModeSpec mode_from_json(const json& j, const std::string& path, bool first, ErrorList* errors) {
  ObjectReader r(j, path, errors);
  ModeSpec m;
  // A start by time (from) or by position (at_position); the first mode's from defaults to 0.
  m.at_position = r.optional_number("at_position");
  if (m.at_position && r.get("from")) {
    r.fail("from", "a mode starts at a time (from) or at a position (at_position), not both");
  } else if (!m.at_position) {
    if (first || r.has("from")) m.from = r.number("from", m.from);
    else r.fail("from", "is required (the start time in s; or at_position, the start position in m)");
  }
  read_fields(r, mode_fields(), m);
  if (r.has(member_key::ramp)) {
    ObjectReader rr = r.object(member_key::ramp);
    for (int k = 0; k < kRampedParams; ++k) m.ramp[k] = rr.number(kRampKeys[k], m.ramp[k]);
    rr.finish();
  }
  r.finish();
  return m;
}

DisturbanceSpec disturbance_from_json(const json& j, const std::string& path, ErrorList* errors) {
  ObjectReader r(j, path, errors);
  DisturbanceSpec d;
  read_fields(r, disturbance_fields(), d);
  if (!r.has(member_key::signal)) r.fail(member_key::signal, "is required");
  read_signal(r, member_key::signal, d.signal);
  r.finish();
  return d;
}

/// A fault's kind, the one field of force, effectiveness, lock_in_place that is given (none:
/// force, the default total failure), and its unparameterizable term.
void read_fault_kind(ObjectReader& r, FaultSpec& f) {
  const int kinds = r.has(member_key::force) + r.has("effectiveness") + r.has(member_key::lock_in_place);
  if (kinds > 1) {
    r.fail(member_key::force, "give only one of force, effectiveness, lock_in_place");
    for (const char* key : {"effectiveness", member_key::lock_in_place}) r.get(key);  // reported once, above
  }
  if (r.has(member_key::force)) {
    f.kind = FaultSpec::Kind::force;
    read_signal(r, member_key::force, f.force);
  } else if (r.has("effectiveness")) {
    f.kind = FaultSpec::Kind::effectiveness;
    f.effectiveness = r.required_number("effectiveness");
  } else if (r.has(member_key::lock_in_place)) {
    if (!r.boolean(member_key::lock_in_place, true)) r.fail(member_key::lock_in_place, "must be true when given");
    f.kind = FaultSpec::Kind::lock_in_place;
  }
  read_signal(r, member_key::unparam, f.unparam);
}

/// The body shared by scenario faults ("from"/"to") and fault commands ("at"/"until"), read in
/// the order of its field list.
FaultSpec fault_body_from_json(ObjectReader& r, FaultKeys keys, double from_default) {
  FaultSpec f;
  for (const SpecField<FaultSpec>& field : fault_fields()) {
    const char* key = renamed(field.key, keys);
    if (field.number == &FaultSpec::effectiveness) read_fault_kind(r, f);
    else if (field.number == &FaultSpec::from) f.from = r.optional_number(key).value_or(from_default);  // required: the caller's
    else read_field(r, field, key, f);
    if (field.range == FieldRange::assigned_id)  // judged as read: an id < 0 leaves nothing to number
      if (std::optional<std::string> e = range_violation(field.range, f.id)) r.fail(key, std::move(*e));
  }
  return f;
}

void read_uncertainty(ObjectReader r, UncertaintySpec& u) {
  read_signal(r, member_key::delta_b, u.delta_b);
  read_signal(r, member_key::delta_c, u.delta_c);
  r.finish();
}

void read_initial(ObjectReader r, InitialSpec& i) {
  read_fields(r, initial_fields(), i);
  r.finish();
}

/// A name among `choices` at `key`, if present; another one is reported.
template <class T, std::size_t N>
void read_choice(ObjectReader& r, const char* key, const EnumNames<T, N>& choices, T& out) {
  if (!r.has(key)) return;
  const std::string s = r.string(key, choices.name_of(out));
  if (const std::optional<T> v = choices.value_of(s)) {
    out = *v;
  } else {
    r.fail(key, choices.unknown(s));
  }
}

/// The key of gain `g` inside `group` ("gains" for "gains.rho"; "" for the controller's own
/// keys), or null when it lives elsewhere.
const char* key_in_group(const GainInfo& g, std::string_view group) {
  const std::string_view path = g.path;
  const std::size_t dot = path.find('.');
  if (dot == std::string_view::npos) return group.empty() ? g.path : nullptr;
  return path.substr(0, dot) == group ? g.path + dot + 1 : nullptr;
}

/// The gain table's settings that live in `group`, read from `r` (the group's object).
void read_gains_in(ObjectReader& r, std::string_view group, ControllerSpec& c) {
  for (const GainInfo& g : gain_table())
    if (const char* key = key_in_group(g, group)) {
      // null or absent: left to scale with the train, or to be derived
      if (g.unset != GainUnset::never) set_gain_value(c, g.name, r.optional_number(key));
      else set_gain_value(c, g.name, r.number(key, *gain_value(c, g.name)));
    }
}

void write_gains_in(json& j, std::string_view group, const ControllerSpec& c) {
  for (const GainInfo& g : gain_table())
    if (const char* key = key_in_group(g, group)) {
      const std::optional<double> v = gain_value(c, g.name);
      if (v) j[key] = *v;
      else if (g.unset == GainUnset::scales_with_train) j[key] = nullptr;
    }
}

void read_controller(ObjectReader r, ControllerSpec& c) {
  read_choice(r, member_key::kind, kControllerKinds, c.kind);
  read_gains_in(r, "", c);
  c.failure_compensation = r.boolean(member_key::failure_compensation, c.failure_compensation);
  c.unknown_disturbance_bounds = r.boolean(member_key::unknown_disturbance_bounds, c.unknown_disturbance_bounds);
  c.paper_signs = r.boolean(member_key::paper_signs, c.paper_signs);
  if (r.has(member_key::gains)) {
    ObjectReader gr = r.object(member_key::gains);
    read_gains_in(gr, member_key::gains, c);
    gr.finish();
  }
  read_array(r, member_key::basis, c.basis, [&](const json& v, const std::string& p, std::size_t) { return signal_at(v, p, r.errors()); });
  if (const json* nd = r.get(member_key::nonlinear_damping)) {
    if (nd->is_boolean()) {
      c.nonlinear_damping = nd->get<bool>();
    } else if (nd->is_null()) {
      c.nonlinear_damping = false;
    } else {
      ObjectReader nr = r.object(member_key::nonlinear_damping);
      c.nonlinear_damping = nr.boolean("enabled", true);
      read_gains_in(nr, member_key::nonlinear_damping, c);
      nr.finish();
    }
  }
  if (r.has(member_key::switching)) {
    ObjectReader sr = r.object(member_key::switching);
    read_choice(sr, "kind", kSwitchingKinds, c.switching);
    read_gains_in(sr, member_key::switching, c);
    sr.finish();
  }
  read_choice(r, member_key::sampling, kSamplingKinds, c.sampling);
  read_choice(r, member_key::anti_windup, kAntiWindupKinds, c.anti_windup);
  if (r.has(member_key::bounds)) {
    ObjectReader br = r.object(member_key::bounds);
    c.mass_max = br.optional_number("mass_max");
    c.max_failed_motors = br.optional_integer("max_failed_motors");
    read_gains_in(br, member_key::bounds, c);
    br.finish();
  }
  if (const json* p = r.get(member_key::projection); p && !p->is_null()) {
    ObjectReader pr = r.object(member_key::projection);
    ProjectionSpec s;
    read_fields(pr, projection_fields(), s);
    pr.finish();
    c.projection = s;
  }
  if (r.has(member_key::pid)) {
    ObjectReader pr = r.object(member_key::pid);
    read_gains_in(pr, member_key::pid, c);
    pr.finish();
  }
  if (r.has(member_key::plugin)) {
    ObjectReader pr = r.object(member_key::plugin);
    c.plugin.library = pr.string("library", c.plugin.library);
    c.plugin.name = pr.string("name", c.plugin.name);
    // The law's own configuration, handed over as text: only it reads it.
    if (const json* config = pr.get("config"); config && !config->is_null()) c.plugin.config = config->dump();
    // Its declared parameters: which names it declares is checked once the law is loaded.
    if (const json* params = pr.get("params"); params && !params->is_null()) {
      ObjectReader vr = pr.object("params");
      if (params->is_object())
        for (const auto& [name, v] : params->items()) c.plugin.params[name] = vr.number(name.c_str(), 0.0);
    }
    pr.finish();
  }
  c.period = r.optional_number("period");
  r.finish();
}

void read_limits(ObjectReader r, LimitsSpec& l) {
  read_fields(r, limits_fields(), l);
  r.finish();
}

ScheduledCommand schedule_entry_from_json(const json& j, const std::string& path, ErrorList* errors) {
  ObjectReader r(j, path, errors);
  ScheduledCommand s;
  s.at = r.required_number("at");
  if (!r.has("op")) {
    r.fail("op", "is required");
    return s;
  }
  const std::string op = r.string("op", "");
  if (op == "fault") {
    s.command = InjectFault{fault_body_from_json(r, {"at", "until"}, s.at)};
  } else if (op == "repair") {
    s.command = repair_command_from_json(r);
  } else if (op == "gains") {
    s.command = gain_update_from_json(r);
  } else {
    r.fail("op", "a schedule entry's op is fault, repair or gains (got \"" + op + "\")");
    return s;
  }
  r.finish();
  return s;
}

/// The section of the scenario a path belongs to ("faults[2].motor" -> "faults"); the run's
/// length and grid are one section.
std::string section_of(const std::string& path) {
  const std::string head = path.substr(0, path.find_first_of(".["));
  for (const SpecField<Scenario>& f : grid_fields())
    if (head == f.key) return "grid";
  return head;
}

/// Validation judges the values read. Where a field could not be read it holds its default, so
/// the rules of its section, and of the sections that depend on it, would judge values nobody
/// wrote: those are left out until the file reads cleanly. Every rule of the other sections is
/// reported alongside the reading errors.
bool judged_unread_values(const std::string& section, const std::set<std::string>& unread) {
  static const std::map<std::string, std::vector<std::string>> depends_on = {
      {member_key::faults, {member_key::train}},  // motors
      {member_key::controller, {member_key::train}},
      {member_key::schedule, {member_key::train, member_key::faults, member_key::controller}},  // motors, fault ids, gains
  };
  if (unread.count(section) || unread.count("")) return true;
  auto it = depends_on.find(section);
  if (it == depends_on.end()) return false;
  for (const std::string& other : it->second)
    if (unread.count(other)) return true;
  return false;
}

}  // namespace

ControllerKind controller_kind(const std::string& s, const std::string& path) {
  if (const std::optional<ControllerKind> k = kControllerKinds.value_of(s)) return *k;
  throw Refusal(path, kControllerKinds.unknown(s));
}

const char* controller_kind_name(ControllerKind k) { return kControllerKinds.name_of(k); }

Signal signal_from_json(const json& j, const std::string& path) { return signal_at(j, path, nullptr); }

json signal_to_json(const Signal& s) {
  json a = json::array();
  for (const SignalTerm& t : s.terms) {
    const SignalTermShape& shape = signal_term_shape(t.kind);
    json term = fields_to_json(shape.fields, t);
    a.push_back(shape.bare ? term : json{{shape.key, std::move(term)}});
  }
  return a;
}

/// The scenario's `line`: inline, or by name through `lines`; the one mode the file may give is
/// the line's base (the train on open, level, straight track), and the reference is the line's.
void read_line(ObjectReader& r, const json& j, Scenario& sc, const LineResolver& lines, ErrorList& errors) {
  const json* v = r.get(member_key::line);
  if (!v || v->is_null()) return;
  const std::size_t before = errors.size();
  LineSpec line;
  if (v->is_string()) {
    if (!lines) {
      r.fail(member_key::line, "a line by name is read by hstsim run (beside the scenario file) or hstsim serve (its lines directory); "
                     "here give the line inline");
      return;
    }
    json named = {{member_key::line, *v}};
    try {
      inline_line(named, lines);
    } catch (const Refusal& e) {
      for (const Error& err : e.errors()) errors.push_back(err);
      return;
    }
    line = line_from_json(named[member_key::line], member_key::line, &errors);
  } else {
    line = line_from_json(*v, member_key::line, &errors);
  }
  if (j.contains(member_key::reference))
    r.fail(member_key::reference, "a line scenario's reference is made from the line's speed limits and stops: remove reference");
  if (const json* modes = j.contains(member_key::modes) ? &j[member_key::modes] : nullptr; modes && modes->is_array()) {
    if (modes->size() > 1)
      r.fail(member_key::modes, "a line scenario gives at most one mode, the train on open, level, straight track (the line makes the "
                      "others)");
    else if (modes->size() == 1 && modes->at(0).is_object())
      for (const char* key : {"from", "at_position"})
        if (modes->at(0).contains(key))
          report(&errors, std::string("modes[0].") + key,
                 "a line scenario's mode is the train on open track, in force everywhere: remove " + std::string(key));
  }
  if (errors.size() != before) return;
  if (!sc.modes.empty()) line.base = sc.modes.front();
  sc.line = std::move(line);
}

Scenario scenario_from_json(const json& j, const LineResolver& lines) {
  ErrorList errors;
  ObjectReader r(j, "", &errors);
  Scenario sc;  // the engine's defaults: {} is Scenario{}
  if (r.get(member_key::compare))  // read, so that it is named once, with the reason
    r.fail(member_key::compare, "controllers side by side are read by hstsim run, serve, snapshot and batch and by POST "
                      "/api/scenario; here a scenario has one controller: remove compare");
  sc.name = r.string(member_key::name, sc.name);
  sc.description = r.string(member_key::description, sc.description);
  read_fields(r, grid_fields(), sc);
  if (r.has(member_key::train)) read_train(r.object(member_key::train), sc.train);
  if (r.has(member_key::reference)) read_reference(r.object(member_key::reference), sc.reference);
  read_array(r, member_key::modes, sc.modes, [&](const json& v, const std::string& p, std::size_t i) {
    return mode_from_json(v, p, i == 0, &errors);
  });
  read_array(r, member_key::disturbance, sc.disturbance,
             [&](const json& v, const std::string& p, std::size_t) { return disturbance_from_json(v, p, &errors); });
  read_array(r, member_key::faults, sc.faults, [&](const json& v, const std::string& p, std::size_t) {
    ObjectReader fr(v, p, &errors);
    if (!fr.has("from")) fr.fail("from", "is required");
    FaultSpec f = fault_body_from_json(fr, {"from", "to"}, 0.0);
    fr.finish();
    return f;
  });
  if (r.has(member_key::uncertainty)) read_uncertainty(r.object(member_key::uncertainty), sc.uncertainty);
  if (r.has(member_key::initial)) read_initial(r.object(member_key::initial), sc.initial);
  if (r.has(member_key::controller)) read_controller(r.object(member_key::controller), sc.controller);
  read_array(r, member_key::schedule, sc.schedule,
             [&](const json& v, const std::string& p, std::size_t) { return schedule_entry_from_json(v, p, &errors); });
  if (r.has(member_key::limits)) read_limits(r.object(member_key::limits), sc.limits);
  read_line(r, j, sc, lines, errors);
  r.finish();
  if (sc.line && errors.empty()) {
    try {
      apply_line(sc, j.contains("duration"));
    } catch (const Refusal& e) {  // the engine's rules of a line, by field ("line.sections[3].to")
      for (const Error& err : e.errors()) errors.push_back(err);
    }
  }

  std::set<std::string> unread;
  for (const Error& e : errors) unread.insert(section_of(e.path));
  for (Error& e : validate(sc))
    if (!judged_unread_values(section_of(e.path), unread)) errors.push_back(std::move(e));
  if (!errors.empty()) throw Refusal(std::move(errors));
  return sc;
}

json scenario_json_from_text(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e400
    throw Refusal("", std::string("malformed JSON: ") + e.what());
  }
}

Scenario scenario_from_text(const std::string& text, const LineResolver& lines) {
  return scenario_from_json(scenario_json_from_text(text), lines);
}

json fault_to_json(const FaultSpec& f) {
  json j = fields_to_json(fault_fields(), f);  // unparam_bound null: the bound of unparam
  if (f.kind == FaultSpec::Kind::force) j[member_key::force] = signal_to_json(f.force);
  if (f.kind == FaultSpec::Kind::lock_in_place) j[member_key::lock_in_place] = true;
  if (!f.unparam.empty()) j[member_key::unparam] = signal_to_json(f.unparam);
  return j;
}

json command_to_json(const Command& c) {
  json j;
  if (const auto* inj = std::get_if<InjectFault>(&c)) {
    json f = fault_to_json(inj->fault);
    j["op"] = "fault";
    for (auto& [k, v] : f.items()) {
      if (k == "from") j["at"] = v;
      else if (k == "to") j["until"] = v;
      else j[k] = v;
    }
  } else if (const auto* rep = std::get_if<RepairFault>(&c)) {
    j["op"] = "repair";
    j["id"] = rep->id;
  } else if (const auto* g = std::get_if<GainUpdate>(&c)) {
    j = gain_update_to_json(*g);
    j["op"] = "gains";
  }
  return j;
}

json gain_update_to_json(const GainUpdate& u) {
  json j = json::object();
  for (const GainInfo& g : gain_table())
    if (const std::optional<double>& v = u.*(g.update)) j[g.name] = *v;
  for (const auto& [flat, v] : u.plugin) j[flat] = v;
  if (u.switching) j["switching"] = *u.switching;
  return j;
}

json scenario_to_json(const Scenario& sc) {
  json j;
  j[member_key::name] = sc.name;
  j[member_key::description] = sc.description;
  write_fields(j, grid_fields(), sc);
  json& train = j[member_key::train];
  write_fields(train, train_fields(), sc.train);
  train[member_key::traction] = effort_curve_to_json(sc.train.traction);
  train[member_key::braking] = effort_curve_to_json(sc.train.braking);
  json tr = json::array();
  for (const ReferenceTransition& t : sc.reference.transitions) tr.push_back(fields_to_json(transition_fields(), t));
  if (!sc.line) {
    json& ref = j[member_key::reference];
    write_fields(ref, reference_fields(), sc.reference);
    ref[member_key::transitions] = std::move(tr);
  }
  json modes = json::array();
  for (const ModeSpec& m : sc.line ? std::vector<ModeSpec>{sc.line->base} : sc.modes) {
    json mj = fields_to_json(mode_fields(), m);
    write_fields(mj, mode_start_fields(), m);
    if (sc.line) mj.erase("from");  // the line's base mode is in force everywhere
    json ramp = json::object();
    for (int k = 0; k < kRampedParams; ++k)
      if (m.ramp[k] > 0) ramp[kRampKeys[k]] = m.ramp[k];
    if (!ramp.empty()) mj[member_key::ramp] = ramp;
    modes.push_back(mj);
  }
  j[member_key::modes] = modes;
  json dist = json::array();
  for (const DisturbanceSpec& d : sc.disturbance) {
    json dj = fields_to_json(disturbance_fields(), d);
    dj[member_key::signal] = signal_to_json(d.signal);
    dist.push_back(std::move(dj));
  }
  j[member_key::disturbance] = dist;
  json faults = json::array();
  for (const FaultSpec& f : sc.faults) faults.push_back(fault_to_json(f));
  j[member_key::faults] = faults;
  j[member_key::uncertainty] = {{member_key::delta_b, signal_to_json(sc.uncertainty.delta_b)},
                      {member_key::delta_c, signal_to_json(sc.uncertainty.delta_c)}};
  write_fields(j[member_key::initial], initial_fields(), sc.initial);

  const ControllerSpec& c = sc.controller;
  json cj;
  cj[member_key::kind] = controller_kind_name(c.kind);
  write_gains_in(cj, "", c);
  write_gains_in(cj[member_key::gains], member_key::gains, c);
  json basis = json::array();
  for (const Signal& s : c.basis) basis.push_back(signal_to_json(s));
  cj[member_key::basis] = basis;
  cj[member_key::failure_compensation] = c.failure_compensation;
  cj[member_key::unknown_disturbance_bounds] = c.unknown_disturbance_bounds;
  cj[member_key::nonlinear_damping] = {{"enabled", c.nonlinear_damping}};
  write_gains_in(cj[member_key::nonlinear_damping], member_key::nonlinear_damping, c);
  cj[member_key::switching] = {{"kind", kSwitchingKinds.name_of(c.switching)}};
  write_gains_in(cj[member_key::switching], member_key::switching, c);
  cj[member_key::paper_signs] = c.paper_signs;
  cj[member_key::sampling] = kSamplingKinds.name_of(c.sampling);
  cj[member_key::anti_windup] = kAntiWindupKinds.name_of(c.anti_windup);
  json bounds = json::object();
  if (c.mass_max) bounds["mass_max"] = *c.mass_max;
  if (c.max_failed_motors) bounds["max_failed_motors"] = *c.max_failed_motors;
  write_gains_in(bounds, member_key::bounds, c);
  cj[member_key::bounds] = bounds;
  cj[member_key::projection] = c.projection ? fields_to_json(projection_fields(), *c.projection) : json(nullptr);
  write_gains_in(cj[member_key::pid], member_key::pid, c);
  // Only a plugin controller names a library: the other kinds' files stay as they were.
  if (c.kind == ControllerKind::plugin)
  {
    json& pj = cj[member_key::plugin];
    if (!c.plugin.library.empty()) pj["library"] = c.plugin.library;
    if (!c.plugin.name.empty()) pj["name"] = c.plugin.name;
    pj["config"] = json::parse(c.plugin.config, nullptr, false);
    if (!c.plugin.params.empty()) pj["params"] = c.plugin.params;
  }
  if (c.period) cj["period"] = *c.period;
  j[member_key::controller] = cj;

  json sched = json::array();
  for (const ScheduledCommand& s : sc.schedule) {
    json e = command_to_json(s.command);
    if (!e.contains("at")) e["at"] = s.at;
    sched.push_back(e);
  }
  j[member_key::schedule] = sched;
  write_fields(j[member_key::limits], limits_fields(), sc.limits);
  if (sc.line) j[member_key::line] = line_to_json(*sc.line);
  return j;
}

Command fault_command_from_json(ObjectReader& r, double now) {
  FaultSpec f = fault_body_from_json(r, {"at", "until"}, now);
  return InjectFault{f};
}

Command repair_command_from_json(ObjectReader& r) {
  // "id", or "fault_id" as a WebSocket command names it (there "id" is the envelope's).
  if (r.has("id") && r.has("fault_id")) r.fail("fault_id", "name the fault with id or fault_id, not both");
  RepairFault rep;
  rep.id = r.has("fault_id") ? r.required_integer("fault_id") : r.required_integer("id");
  return rep;
}

GainUpdate gain_update_from_json(ObjectReader& r) {
  GainUpdate g;
  for (const GainInfo& gain : gain_table())
    if (r.has(gain.name)) g.*(gain.update) = r.number(gain.name, 0.0);
  // A plugin law's parameters by flat name: whether the law in use declares one is the
  // simulation's to judge (apply_gains).
  for (const std::string& key : r.keys())
    if (key.rfind("plugin.", 0) == 0) g.plugin[key] = r.number(key.c_str(), 0.0);
  if (r.has("switching")) g.switching = r.string("switching", "sign");
  return g;
}

}  // namespace hstsim::codec
