#include "server/codec/scenario_codec.hpp"

#include <cmath>

namespace hstsim::codec {

using nlohmann::json;

namespace {

constexpr const char* kRampNames[kRampedParams] = {"a", "b", "c", "theta", "D"};

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

SignalTerm term_from_json(const json& j, const std::string& path) {
  if (j.is_number()) return SignalTerm::constant(j.get<double>());
  ObjectReader r(j, path);
  if (j.size() != 1) throw CodecError(path, "a signal term has exactly one of const, sine, exp_rise");
  SignalTerm t;
  if (r.has("const")) {
    t = SignalTerm::constant(as_number(*r.get("const"), r.path("const")));
  } else if (r.has("sine")) {
    ObjectReader s(*r.get("sine"), r.path("sine"));
    t = SignalTerm::sine(s.required_number("amp"), s.required_number("omega"), s.number("phase", 0.0));
    s.finish();
  } else if (r.has("exp_rise")) {
    ObjectReader s(*r.get("exp_rise"), r.path("exp_rise"));
    t = SignalTerm::exp_rise(s.required_number("amp"), s.required_number("rate"));
    s.finish();
  }
  r.finish();  // reports an unknown term name
  return t;
}

TrainSpec train_from_json(const json& j, const std::string& path) {
  ObjectReader r(j, path);
  TrainSpec t;
  t.mass = r.number("mass", t.mass);
  t.motors = r.integer("motors", t.motors);
  t.max_motor_force = r.number_or_inf("max_motor_force", kInf);
  r.finish();
  return t;
}

ReferenceSpec reference_from_json(const json& j, const std::string& path) {
  ObjectReader r(j, path);
  ReferenceSpec ref;
  ref.x0 = r.number("x0", 0.0);
  if (const json* tr = r.get("transitions")) {
    const std::string p = r.path("transitions");
    if (!tr->is_array()) throw CodecError(p, std::string("expected an array, got ") + type_name(*tr));
    for (std::size_t i = 0; i < tr->size(); ++i) {
      ObjectReader t((*tr)[i], index_path(p, i));
      ref.transitions.push_back({t.required_number("t0"), t.required_number("t1"), t.required_number("v0"),
                                 t.required_number("v1")});
      t.finish();
    }
  }
  r.finish();
  return ref;
}

/// MODEL.md's speed profile, the default reference.
ReferenceSpec paper_reference() {
  return {0.0, {{0, 300, 0, 50}, {500, 700, 50, 80}, {1300, 1500, 80, 50}, {1700, 2000, 50, 0}}};
}

ModeSpec mode_from_json(const json& j, const std::string& path, bool first) {
  ObjectReader r(j, path);
  ModeSpec m;
  m.from = first ? r.number("from", 0.0) : r.required_number("from");
  m.mass = r.number("mass", 0.0);
  m.a = r.number("a", 0.0);
  m.b = r.number("b", 0.0);
  m.c = r.number("c", 0.0);
  m.theta_deg = r.number("theta_deg", 0.0);
  m.D = r.number("D", 0.0);
  if (const json* ramp = r.get("ramp")) {
    ObjectReader rr(*ramp, r.path("ramp"));
    for (int k = 0; k < kRampedParams; ++k) m.ramp[k] = rr.number(kRampNames[k], 0.0);
    rr.finish();
  }
  r.finish();
  return m;
}

DisturbanceSpec disturbance_from_json(const json& j, const std::string& path) {
  ObjectReader r(j, path);
  DisturbanceSpec d;
  d.from = r.required_number("from");
  d.to = r.number_or_inf("to", kInf);
  d.bound = r.optional_number("bound");
  const json* s = r.get("signal");
  if (!s) throw CodecError(r.path("signal"), "is required");
  d.signal = signal_from_json(*s, r.path("signal"));
  r.finish();
  return d;
}

/// The body shared by scenario faults ("from"/"to") and fault commands ("at"/"until").
FaultSpec fault_body_from_json(ObjectReader& r, const char* from_key, const char* to_key, double from_default) {
  FaultSpec f;
  f.id = r.integer("id", 0);
  if (f.id < 0) throw CodecError(r.path("id"), "must be >= 1");
  f.motor = r.required_integer("motor");
  f.from = from_default;
  if (r.has(from_key)) {
    const std::optional<double> from = r.optional_number(from_key);
    if (from) f.from = *from;
  } else {
    r.get(from_key);
  }
  f.to = r.number_or_inf(to_key, kInf);
  const int kinds = r.has("force") + r.has("effectiveness") + r.has("lock_in_place");
  if (kinds > 1) throw CodecError(r.path("force"), "give only one of force, effectiveness, lock_in_place");
  if (const json* force = r.get("force")) {
    f.kind = FaultSpec::Kind::force;
    f.force = signal_from_json(*force, r.path("force"));
  } else if (r.has("effectiveness")) {
    f.kind = FaultSpec::Kind::effectiveness;
    f.effectiveness = r.required_number("effectiveness");
  } else if (r.has("lock_in_place")) {
    if (!r.boolean("lock_in_place", false)) throw CodecError(r.path("lock_in_place"), "must be true when given");
    f.kind = FaultSpec::Kind::lock_in_place;
  } else {
    f.kind = FaultSpec::Kind::force;  // documented default: total failure
    f.force = constant_signal(0.0);
  }
  if (const json* u = r.get("unparam")) f.unparam = signal_from_json(*u, r.path("unparam"));
  f.unparam_bound = r.number("unparam_bound", f.unparam.bound());
  return f;
}

UncertaintySpec uncertainty_from_json(const json& j, const std::string& path) {
  ObjectReader r(j, path);
  UncertaintySpec u;
  if (const json* b = r.get("delta_b")) u.delta_b = signal_from_json(*b, r.path("delta_b"));
  if (const json* c = r.get("delta_c")) u.delta_c = signal_from_json(*c, r.path("delta_c"));
  r.finish();
  return u;
}

InitialSpec initial_from_json(const json& j, const std::string& path) {
  ObjectReader r(j, path);
  InitialSpec i;
  i.x = r.number("x", 0.0);
  i.v = r.number("v", 0.0);
  i.estimate_ratio = r.number("estimate_ratio", 0.9);
  r.finish();
  return i;
}

}  // namespace

ControllerKind controller_kind(const std::string& s, const std::string& path) {
  if (s == "adaptive") return ControllerKind::adaptive;
  if (s == "fixed_gain") return ControllerKind::fixed_gain;
  if (s == "pid") return ControllerKind::pid;
  throw CodecError(path, "unknown controller kind \"" + s + "\" (adaptive, fixed_gain, pid)");
}

const char* controller_kind_name(ControllerKind k) {
  switch (k) {
    case ControllerKind::adaptive: return "adaptive";
    case ControllerKind::fixed_gain: return "fixed_gain";
    case ControllerKind::pid: return "pid";
  }
  return "adaptive";
}

namespace {

ControllerSpec controller_from_json(const json& j, const std::string& path, const TrainSpec& train) {
  ObjectReader r(j, path);
  ControllerSpec c;
  c.kind = controller_kind(r.string("kind", "adaptive"), r.path("kind"));
  c.r1 = r.number("r1", c.r1);
  c.r2 = r.number("r2", c.r2);
  c.failure_compensation = r.boolean("failure_compensation", false);
  c.unknown_disturbance_bounds = r.boolean("unknown_disturbance_bounds", false);
  c.paper_signs = r.boolean("paper_signs", false);
  c.sigma = r.number("sigma", 0.0);

  // Defaults that scale with the train (MODEL.md: each loop normalised by its regressor size).
  const double M = train.mass;
  const int n = std::max(1, train.motors);
  c.gains.rho = 0.1 * (c.failure_compensation ? M / n : M) / (0.35 * 0.35);
  c.gains.xi = 20.0 * M;
  c.gains.rho_knu = 0.5 * M / (n * 2e5 * 2e5);
  if (const json* g = r.get("gains")) {
    ObjectReader gr(*g, r.path("gains"));
    AdaptationGains& G = c.gains;
    G.a = gr.number("a", G.a);
    G.b = gr.number("b", G.b);
    G.c = gr.number("c", G.c);
    G.theta = gr.number("theta", G.theta);
    G.D = gr.number("D", G.D);
    G.rho = gr.number("rho", G.rho);
    G.xi = gr.number("xi", G.xi);
    G.rho_knu = gr.number("rho_knu", G.rho_knu);
    G.lambda = gr.number("lambda", G.lambda);
    gr.finish();
  }
  if (const json* b = r.get("basis")) {
    const std::string p = r.path("basis");
    if (!b->is_array()) throw CodecError(p, std::string("expected an array of signals, got ") + type_name(*b));
    for (std::size_t i = 0; i < b->size(); ++i) c.basis.push_back(signal_from_json((*b)[i], index_path(p, i)));
  }
  if (const json* nd = r.get("nonlinear_damping")) {
    const std::string p = r.path("nonlinear_damping");
    if (nd->is_boolean()) {
      c.nonlinear_damping = nd->get<bool>();
    } else if (nd->is_null()) {
      c.nonlinear_damping = false;
    } else {
      ObjectReader nr(*nd, p);
      c.nonlinear_damping = nr.boolean("enabled", true);
      c.k1 = nr.number("k1", c.k1);
      c.k2 = nr.number("k2", c.k2);
      nr.finish();
    }
  }
  if (const json* sw = r.get("switching")) {
    ObjectReader sr(*sw, r.path("switching"));
    const std::string kind = sr.string("kind", "sign");
    if (kind == "sign") c.switching = SwitchingKind::sign;
    else if (kind == "sat") c.switching = SwitchingKind::sat;
    else throw CodecError(sr.path("kind"), "must be \"sign\" or \"sat\"");
    c.eps = sr.number("eps", c.eps);
    sr.finish();
  }
  {
    const std::string s = r.string("sampling", "continuous");
    if (s == "continuous") c.sampling = SamplingKind::continuous;
    else if (s == "zoh") c.sampling = SamplingKind::zoh;
    else throw CodecError(r.path("sampling"), "must be \"continuous\" or \"zoh\"");
  }
  if (const json* b = r.get("bounds")) {
    ObjectReader br(*b, r.path("bounds"));
    c.mass_max = br.number("mass_max", 0.0);
    c.max_failed_motors = br.integer("max_failed_motors", -1);
    if (br.has("delta0")) {
      c.delta0 = br.number("delta0", -1.0);
      if (c.delta0 < 0) throw CodecError(br.path("delta0"), "must be >= 0");
    }
    if (c.mass_max < 0 || (br.has("mass_max") && c.mass_max == 0))
      throw CodecError(br.path("mass_max"), "must be > 0");
    if (br.has("max_failed_motors") && c.max_failed_motors < 0)
      throw CodecError(br.path("max_failed_motors"), "must be >= 0");
    br.finish();
  }
  if (const json* p = r.get("projection"); p && !p->is_null()) {
    ObjectReader pr(*p, r.path("projection"));
    ProjectionSpec s;
    s.rho_min = pr.number("rho_min", 0.0);
    s.rho_max = pr.number_or_inf("rho_max", kInf);
    s.rho_knu_min = pr.number("rho_knu_min", 0.0);
    s.rho_knu_max = pr.number_or_inf("rho_knu_max", kInf);
    pr.finish();
    c.projection = s;
  }
  if (const json* pid = r.get("pid")) {
    ObjectReader pr(*pid, r.path("pid"));
    c.kp = pr.number("kp", c.kp);
    c.ki = pr.number("ki", c.ki);
    c.kd = pr.number("kd", c.kd);
    pr.finish();
  }
  r.finish();
  return c;
}

LimitsSpec limits_from_json(const json& j, const std::string& path) {
  ObjectReader r(j, path);
  LimitsSpec l;
  l.max_abs_e = r.number("max_abs_e", l.max_abs_e);
  l.max_abs_v = r.number("max_abs_v", l.max_abs_v);
  r.finish();
  return l;
}

ScheduledCommand schedule_entry_from_json(const json& j, const std::string& path) {
  ObjectReader r(j, path);
  ScheduledCommand s;
  s.at = r.required_number("at");
  const std::string op = r.required_string("op");
  if (op == "fault") {
    s.command = InjectFault{fault_body_from_json(r, "at", "until", s.at)};
  } else if (op == "repair") {
    s.command = repair_command_from_json(r);
  } else if (op == "gains") {
    s.command = gain_update_from_json(r);
  } else {
    throw CodecError(r.path("op"), "a schedule entry's op is fault, repair or gains (got \"" + op + "\")");
  }
  r.finish();
  return s;
}

template <class T, class F>
std::vector<T> array_of(ObjectReader& r, const char* key, F&& read) {
  std::vector<T> out;
  const json* a = r.get(key);
  if (!a) return out;
  const std::string p = r.path(key);
  if (!a->is_array()) throw CodecError(p, std::string("expected an array, got ") + type_name(*a));
  for (std::size_t i = 0; i < a->size(); ++i) out.push_back(read((*a)[i], index_path(p, i), i));
  return out;
}

}  // namespace

Signal signal_from_json(const json& j, const std::string& path) {
  Signal s;
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) s.terms.push_back(term_from_json(j[i], index_path(path, i)));
  } else if (j.is_object() || j.is_number()) {
    s.terms.push_back(term_from_json(j, path));
  } else {
    throw CodecError(path, std::string("expected a signal (a list of terms), got ") + type_name(j));
  }
  return s;
}

json signal_to_json(const Signal& s) {
  json a = json::array();
  for (const SignalTerm& t : s.terms) {
    switch (t.kind) {
      case SignalTerm::Kind::constant: a.push_back({{"const", t.amp}}); break;
      case SignalTerm::Kind::sine:
        a.push_back({{"sine", {{"amp", t.amp}, {"omega", t.omega}, {"phase", t.phase}}}});
        break;
      case SignalTerm::Kind::exp_rise: a.push_back({{"exp_rise", {{"amp", t.amp}, {"rate", t.rate}}}}); break;
    }
  }
  return a;
}

Scenario scenario_from_json(const json& j) {
  ObjectReader r(j, "");
  Scenario sc;
  sc.name = r.string("name", sc.name);
  sc.description = r.string("description", "");
  sc.duration = r.number("duration", sc.duration);
  sc.dt = r.number("dt", sc.dt);
  sc.output_every = r.number("output_every", sc.output_every);
  if (const json* t = r.get("train")) sc.train = train_from_json(*t, "train");
  sc.reference = r.has("reference") ? reference_from_json(*r.get("reference"), "reference") : paper_reference();
  sc.modes = array_of<ModeSpec>(r, "modes", [](const json& v, const std::string& p, std::size_t i) {
    return mode_from_json(v, p, i == 0);
  });
  if (!r.has("modes")) sc.modes = {ModeSpec{0, 0, 8.63e-3, 7.295e-6, 1.12e-6, 0, 0, {}}};
  sc.disturbance = array_of<DisturbanceSpec>(
      r, "disturbance", [](const json& v, const std::string& p, std::size_t) { return disturbance_from_json(v, p); });
  sc.faults = array_of<FaultSpec>(r, "faults", [](const json& v, const std::string& p, std::size_t) {
    ObjectReader fr(v, p);
    FaultSpec f = fault_body_from_json(fr, "from", "to", 0.0);
    if (!fr.has("from")) throw CodecError(fr.path("from"), "is required");
    fr.finish();
    return f;
  });
  if (const json* u = r.get("uncertainty")) sc.uncertainty = uncertainty_from_json(*u, "uncertainty");
  if (const json* i = r.get("initial")) sc.initial = initial_from_json(*i, "initial");
  {
    static const json empty = json::object();
    const json* c = r.get("controller");
    sc.controller = controller_from_json(c ? *c : empty, "controller", sc.train);
  }
  sc.schedule = array_of<ScheduledCommand>(
      r, "schedule", [](const json& v, const std::string& p, std::size_t) { return schedule_entry_from_json(v, p); });
  if (const json* l = r.get("limits")) sc.limits = limits_from_json(*l, "limits");
  r.finish();

  std::vector<Error> errors = validate(sc);
  if (!errors.empty()) throw CodecError(std::move(errors));
  return sc;
}

Scenario scenario_from_text(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e400
    throw CodecError("", std::string("malformed JSON: ") + e.what());
  }
  return scenario_from_json(j);
}

json fault_to_json(const FaultSpec& f) {
  json j;
  if (f.id) j["id"] = f.id;
  j["motor"] = f.motor;
  j["from"] = f.from;
  j["to"] = number_or_null(f.to);
  switch (f.kind) {
    case FaultSpec::Kind::force: j["force"] = signal_to_json(f.force); break;
    case FaultSpec::Kind::effectiveness: j["effectiveness"] = f.effectiveness; break;
    case FaultSpec::Kind::lock_in_place: j["lock_in_place"] = true; break;
  }
  if (!f.unparam.empty()) j["unparam"] = signal_to_json(f.unparam);
  j["unparam_bound"] = f.unparam_bound;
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
    j["op"] = "gains";
    auto put = [&](const char* name, const std::optional<double>& v) {
      if (v) j[name] = *v;
    };
    put("r1", g->r1);
    put("r2", g->r2);
    put("gamma_a", g->gamma_a);
    put("gamma_b", g->gamma_b);
    put("gamma_c", g->gamma_c);
    put("gamma_theta", g->gamma_theta);
    put("gamma_D", g->gamma_D);
    put("gamma_rho", g->gamma_rho);
    put("gamma_xi", g->gamma_xi);
    put("gamma_rho_knu", g->gamma_rho_knu);
    put("gamma_lambda", g->gamma_lambda);
    put("k1", g->k1);
    put("k2", g->k2);
    put("eps", g->eps);
    put("sigma", g->sigma);
    put("delta0", g->delta0);
    put("kp", g->kp);
    put("ki", g->ki);
    put("kd", g->kd);
    if (g->switching) j["switching"] = *g->switching;
  }
  return j;
}

json scenario_to_json(const Scenario& sc) {
  json j;
  j["name"] = sc.name;
  j["description"] = sc.description;
  j["duration"] = sc.duration;
  j["dt"] = sc.dt;
  j["output_every"] = sc.output_every;
  j["train"] = {{"mass", sc.train.mass}, {"motors", sc.train.motors},
                {"max_motor_force", number_or_null(sc.train.max_motor_force)}};
  json tr = json::array();
  for (const ReferenceTransition& t : sc.reference.transitions)
    tr.push_back({{"t0", t.t0}, {"t1", t.t1}, {"v0", t.v0}, {"v1", t.v1}});
  j["reference"] = {{"x0", sc.reference.x0}, {"transitions", tr}};
  json modes = json::array();
  for (const ModeSpec& m : sc.modes) {
    json mj = {{"from", m.from}, {"mass", m.mass}, {"a", m.a}, {"b", m.b}, {"c", m.c}, {"theta_deg", m.theta_deg}, {"D", m.D}};
    json ramp = json::object();
    for (int k = 0; k < kRampedParams; ++k)
      if (m.ramp[k] > 0) ramp[kRampNames[k]] = m.ramp[k];
    if (!ramp.empty()) mj["ramp"] = ramp;
    modes.push_back(mj);
  }
  j["modes"] = modes;
  json dist = json::array();
  for (const DisturbanceSpec& d : sc.disturbance)
    dist.push_back({{"from", d.from}, {"to", number_or_null(d.to)}, {"bound", d.bound ? json(*d.bound) : json(nullptr)},
                    {"signal", signal_to_json(d.signal)}});
  j["disturbance"] = dist;
  json faults = json::array();
  for (const FaultSpec& f : sc.faults) faults.push_back(fault_to_json(f));
  j["faults"] = faults;
  j["uncertainty"] = {{"delta_b", signal_to_json(sc.uncertainty.delta_b)}, {"delta_c", signal_to_json(sc.uncertainty.delta_c)}};
  j["initial"] = {{"x", sc.initial.x}, {"v", sc.initial.v}, {"estimate_ratio", sc.initial.estimate_ratio}};

  const ControllerSpec& c = sc.controller;
  json cj;
  cj["kind"] = controller_kind_name(c.kind);
  cj["r1"] = c.r1;
  cj["r2"] = c.r2;
  const AdaptationGains& G = c.gains;
  cj["gains"] = {{"a", G.a}, {"b", G.b}, {"c", G.c}, {"theta", G.theta}, {"D", G.D}, {"rho", G.rho},
                 {"xi", G.xi}, {"rho_knu", G.rho_knu}, {"lambda", G.lambda}};
  json basis = json::array();
  for (const Signal& s : c.basis) basis.push_back(signal_to_json(s));
  cj["basis"] = basis;
  cj["failure_compensation"] = c.failure_compensation;
  cj["unknown_disturbance_bounds"] = c.unknown_disturbance_bounds;
  cj["nonlinear_damping"] = {{"enabled", c.nonlinear_damping}, {"k1", c.k1}, {"k2", c.k2}};
  cj["switching"] = {{"kind", c.switching == SwitchingKind::sign ? "sign" : "sat"}, {"eps", c.eps}};
  cj["paper_signs"] = c.paper_signs;
  cj["sampling"] = c.sampling == SamplingKind::continuous ? "continuous" : "zoh";
  json bounds = json::object();
  if (c.mass_max > 0) bounds["mass_max"] = c.mass_max;
  if (c.max_failed_motors >= 0) bounds["max_failed_motors"] = c.max_failed_motors;
  if (c.delta0 >= 0) bounds["delta0"] = c.delta0;
  cj["bounds"] = bounds;
  if (c.projection) {
    const ProjectionSpec& p = *c.projection;
    cj["projection"] = {{"rho_min", p.rho_min}, {"rho_max", number_or_null(p.rho_max)}, {"rho_knu_min", p.rho_knu_min},
                        {"rho_knu_max", number_or_null(p.rho_knu_max)}};
  } else {
    cj["projection"] = nullptr;
  }
  cj["sigma"] = c.sigma;
  cj["pid"] = {{"kp", c.kp}, {"ki", c.ki}, {"kd", c.kd}};
  j["controller"] = cj;

  json sched = json::array();
  for (const ScheduledCommand& s : sc.schedule) {
    json e = command_to_json(s.command);
    if (!e.contains("at")) e["at"] = s.at;
    sched.push_back(e);
  }
  j["schedule"] = sched;
  j["limits"] = {{"max_abs_e", sc.limits.max_abs_e}, {"max_abs_v", sc.limits.max_abs_v}};
  return j;
}

Command fault_command_from_json(ObjectReader& r, double now) {
  FaultSpec f = fault_body_from_json(r, "at", "until", now);
  return InjectFault{f};
}

Command repair_command_from_json(ObjectReader& r) {
  // "id", or "fault_id" as a WebSocket command names it (there "id" is the envelope's).
  if (r.has("id") && r.has("fault_id")) throw CodecError(r.path("fault_id"), "name the fault with id or fault_id, not both");
  RepairFault rep;
  rep.id = r.has("fault_id") ? r.required_integer("fault_id") : r.required_integer("id");
  return rep;
}

GainUpdate gain_update_from_json(ObjectReader& r) {
  GainUpdate g;
  auto num = [&](const char* name, std::optional<double>& dst) {
    if (r.has(name)) dst = r.number(name, 0.0);
  };
  num("r1", g.r1);
  num("r2", g.r2);
  num("gamma_a", g.gamma_a);
  num("gamma_b", g.gamma_b);
  num("gamma_c", g.gamma_c);
  num("gamma_theta", g.gamma_theta);
  num("gamma_D", g.gamma_D);
  num("gamma_rho", g.gamma_rho);
  num("gamma_xi", g.gamma_xi);
  num("gamma_rho_knu", g.gamma_rho_knu);
  num("gamma_lambda", g.gamma_lambda);
  num("k1", g.k1);
  num("k2", g.k2);
  num("eps", g.eps);
  num("sigma", g.sigma);
  num("delta0", g.delta0);
  num("kp", g.kp);
  num("ki", g.ki);
  num("kd", g.kd);
  if (r.has("switching")) g.switching = r.string("switching", "sign");
  return g;
}

}  // namespace hstsim::codec
