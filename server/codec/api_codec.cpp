#include "server/codec/api_codec.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "engine/core/enum_names.hpp"
#include "engine/core/field_checker.hpp"
#include "engine/core/gain_rules.hpp"
#include "engine/core/plugin_law.hpp"
#include "server/codec/api_vocabulary.hpp"
#include "server/codec/history_fields.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/run_status.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::codec {

using nlohmann::json;
using runtime::Control;
using runtime::RunnerCommand;

namespace {

/// "1..1000": a range as the refusals write it.
std::string range_text(int lo, int hi) { return std::to_string(lo) + ".." + std::to_string(hi); }

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::uint64_t epoch_of(const std::shared_ptr<const runtime::SessionInfo>& session) { return session ? session->epoch : 0; }

/// The sample fields a compared run shows: t, x, v, e, ev, F, nu0, V2 (null until the monitor has
/// a value). state_to_json's sample is these and the rest of the Sample.
json run_sample_json(const Sample& p) {
  return {{"t", p.p.t},   {"x", p.p.x}, {"v", p.p.v},     {"e", p.p.e},
          {"ev", p.p.ev}, {"F", p.p.F}, {"nu0", p.p.nu0}, {"V2", finite_or_null(p.v2)}};
}

json error_entry(const Error& e) {
  return {{"message", e.message}, {"field", e.path}, {"kind", error_kind_name(e.kind)}};
}

/// [{"mode": 1, "from", "label"}, ...] of the loaded scenario; a mode by position has
/// "from": null and its "at_position".
json modes_json(const runtime::Snapshot& s) {
  json a = json::array();
  if (s.modes)
    for (std::size_t i = 0; i < s.modes->size(); ++i) {
      const runtime::ModeView& m = (*s.modes)[i];
      json j = {{"mode", i + 1}, {"from", finite_or_null(m.from)}, {"label", m.label}};
      if (m.at_position) j["at_position"] = *m.at_position;
      a.push_back(std::move(j));
    }
  return a;
}


void append_number(std::string& out, double v, int significant) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[40];
  std::to_chars_result r = significant > 0 ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, significant)
                                           : std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// The channels the run fills, as the trace CSV has them (trace_csv.hpp).
void append_columns(std::string& out, const runtime::HistoryColumns& h, int significant) {
  for (int k = 0; k < LightSample::channels(h.xi); ++k) {
    out += ",\"";
    out += LightSample::name(k);
    out += "\":[";
    // Time keeps full precision: it is the axis every other column is plotted against.
    const int digits = k == LightSample::t ? 0 : significant;
    const std::vector<double>& col = h.c[k];
    for (std::size_t i = 0; i < col.size(); ++i) {
      if (i) out += ',';
      append_number(out, col[i], digits);
    }
    out += ']';
  }
}

}  // namespace

json parse_json(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw Refusal("", std::string("malformed JSON: ") + e.what());
  }
}

RunnerCommand control_from_json(const json& body) {
  ObjectReader r(body, "");
  const std::string action = r.required_string("action");
  Control c;
  const std::optional<Control::Action> a = Control::kActions.value_of(action);
  if (!a) throw Refusal("action", "must be " + Control::kActions.alternatives() + " (got \"" + action + "\")");
  c.action = *a;
  if (r.has("steps")) {
    if (c.action != Control::Action::step) throw Refusal("steps", "only with action step");
    const int steps = r.integer("steps", 1);
    if (steps < runtime::kMinStepsPerCommand || steps > runtime::kMaxStepsPerCommand)
      throw Refusal("steps", "must be within " + range_text(runtime::kMinStepsPerCommand, runtime::kMaxStepsPerCommand));
    c.steps = static_cast<std::uint64_t>(steps);
  }
  r.finish();
  return c;
}

RunnerCommand speed_from_json(const json& body) {
  ObjectReader r(body, "");
  const json* f = r.get("factor");
  const std::string range = range_text(runtime::kMinSpeedFactor, runtime::kMaxSpeedFactor);
  if (!f) throw Refusal("factor", "is required (" + range + " or \"max\")");
  runtime::Speed s;
  if (f->is_string()) {
    if (f->get<std::string>() != "max") throw Refusal("factor", "must be a number " + range + " or \"max\"");
    s.max = true;
  } else {
    s.factor = as_number(*f, "factor");
    if (!(s.factor >= runtime::kMinSpeedFactor && s.factor <= runtime::kMaxSpeedFactor))
      throw Refusal("factor", "must be within " + range + " (or \"max\")");
  }
  r.finish();
  return s;
}

RunnerCommand scenario_from_body(const json& body, const LineResolver& lines, const PluginLoader& plugins) {
  if (!body.is_object()) throw Refusal("", std::string("expected a scenario object or {\"preset\": NAME}, got ") + type_name(body));
  json scenario = body;
  if (body.contains("preset")) {
    ObjectReader r(body, "");
    const std::string name = r.required_string("preset");
    const json* compare = r.get("compare");
    r.finish();
    const std::string_view text = preset_text(name);
    if (text.empty()) throw Refusal("preset", "unknown preset \"" + name + "\" (" + join_names(preset_names()) + ")");
    scenario = scenario_json_from_text(std::string(text));
    if (compare) scenario["compare"] = *compare;
  }
  ScenarioRequest request;
  request.source = std::move(scenario);
  request.lines = lines;
  request.named_plugins = plugins;
  return load_scenario_request(request);
}

RunnerCommand fault_from_body(const json& body) {
  ObjectReader r(body, "");
  Command c = fault_command_from_json(r, runtime::kNow);
  r.finish();
  return c;
}

RunnerCommand gains_from_body(const json& body, const ControllerSpec& current) {
  ObjectReader r(body, "");
  if (body.empty())
    throw Refusal("", "no gain given (any of r1, r2, gamma_a, ..., k1, k2, eps, switching, or a plugin law's plugin.LAW.PARAM)");
  GainUpdate g = gain_update_from_json(r);
  r.finish();
  // A plugin law's parameters are the runs' to check (a comparison's lead may run another law).
  GainUpdate builtin = g;
  builtin.plugin.clear();
  ControllerSpec check = current;
  if (auto err = apply_gains(check, builtin)) throw Refusal({std::move(*err)});
  return Command{g};
}

WsCommand ws_command_from_json(const json& message, json& id, const ControllerSpec& current, const LineResolver& lines,
                               const PluginLoader& plugins) {
  if (!message.is_object()) throw Refusal("", std::string("expected a JSON object, got ") + type_name(message));
  if (auto it = message.find("id"); it != message.end()) {
    if (!it->is_string() && !it->is_number_integer()) throw Refusal("id", "must be a string or an integer");
    id = *it;
  }
  auto type = message.find("type");
  if (type == message.end() || !type->is_string() || *type != "command")
    throw Refusal("type", "the server accepts {\"type\": \"command\", ...} messages");
  auto op = message.find("op");
  if (op == message.end() || !op->is_string())
    throw Refusal("op", "is required: control, speed, fault, repair, gains or scenario");
  WsCommand out;
  out.id = id;
  out.op = op->get<std::string>();
  // The REST body is the message without its envelope.
  json body = message;
  body.erase("type");
  body.erase("id");
  body.erase("op");
  if (out.op == "control") {
    out.command = control_from_json(body);
  } else if (out.op == "speed") {
    out.command = speed_from_json(body);
  } else if (out.op == "fault") {
    out.command = fault_from_body(body);
  } else if (out.op == "repair") {
    // "id" is the envelope's (the answer echoes it): the fault is named by "fault_id".
    ObjectReader r(body, "");
    const int fault = r.required_integer("fault_id");
    if (fault < 1) throw Refusal("fault_id", "must be a positive integer");
    out.command = Command{RepairFault{fault}};
    r.finish();
  } else if (out.op == "gains") {
    out.command = gains_from_body(body, current);
  } else if (out.op == "scenario") {
    out.command = scenario_from_body(body.contains("scenario") ? body["scenario"] : body, lines, plugins);
  } else {
    throw Refusal("op", "unknown op \"" + out.op + "\" (control, speed, fault, repair, gains, scenario)");
  }
  return out;
}

json error_json(const std::string& field, const std::string& message) {
  return {{"error", {{"message", message}, {"field", field}}}};
}

json error_json(const Error& error) { return {{"error", error_entry(error)}}; }

json ws_error_message(const json& id, const std::string& op, json body) {
  body["type"] = "error";
  body["id"] = id;
  if (!op.empty()) body["op"] = op;
  return body;
}

json error_json(const std::vector<Error>& errors) {
  if (errors.empty()) return error_json("", "refused");
  json j = error_json(errors.front());
  if (errors.size() > 1) {
    json all = json::array();
    for (const Error& e : errors) all.push_back(error_entry(e));
    j["errors"] = all;
  }
  return j;
}

json gains_to_json(const ControllerSpec& c, const DesignBounds& b) {
  json j = json::object();
  // A run's controller has every gain resolved, and its bounds say what delta0 is in use, also
  // when the scenario left it to be derived.
  for (const GainInfo& g : gain_table()) j[g.name] = gain_value(c, g.name).value_or(0.0);
  j["delta0"] = b.delta0;
  j["switching"] = kSwitchingKinds.name_of(c.switching);
  if (const hstsim_controller* law = c.kind == ControllerKind::plugin ? c.plugin.law.get() : nullptr)
    for (int i = 0; i < law->n_params; ++i) j[plugin_gain_name(*law, i)] = plugin_param_value(c, i);
  return j;
}

json gain_schema_json(const PluginCatalog& plugins) {
  json gains = json::array();
  for (const GainInfo& g : gain_table())
    gains.push_back({{"name", g.name},
                     {"symbol", g.symbol},
                     {"unit", g.unit},
                     {"description", g.description},
                     {"scenario_field", std::string("controller.") + g.path},
                     {"minimum", 0},
                     {"exclusive_minimum", g.strictly_positive}});
  for (const auto& [name, law] : plugins.laws())
    for (int i = 0; i < law->n_params; ++i) {
      const hstsim_controller_param& p = law->params[i];
      gains.push_back({{"name", plugin_gain_name(*law, i)},
                       {"symbol", name + "." + p.name},
                       {"unit", ""},
                       {"description", "parameter " + std::string(p.name) + " of the plugin law " + name + " (declared default " +
                                           format_number(p.default_value) + ")"},
                       {"scenario_field", std::string("controller.plugin.params.") + p.name},
                       {"minimum", p.min},
                       {"maximum", p.max},
                       {"exclusive_minimum", false},
                       {"plugin", name}});
    }
  return {{"gains", gains}, {"switching", kSwitchingKinds.list()}};
}

json controllers_json(const PluginCatalog& plugins) {
  json list = json::array();
  for (const auto& [name, law] : plugins.laws()) {
    json params = json::array();
    for (int i = 0; i < law->n_params; ++i) {
      const hstsim_controller_param& p = law->params[i];
      params.push_back({{"name", p.name},
                        {"gain", plugin_gain_name(*law, i)},
                        {"default", p.default_value},
                        {"minimum", p.min},
                        {"maximum", p.max}});
    }
    list.push_back({{"name", name},
                    {"form", law->form == HSTSIM_FORM_DISCRETE ? "discrete" : "continuous"},
                    {"command", law->command == HSTSIM_COMMAND_TOTAL_FORCE ? "total_force" : "per_motor"},
                    {"states", law->n_states},
                    {"params", params}});
  }
  return {{"controllers", list}};
}

json meta_json(bool plugins_loaded) {
  json enums = json::object(), ranges = json::object(), kind_labels = json::object();
  for (const ApiEnum& e : api_enums()) enums[e.name] = e.values;
  if (plugins_loaded) enums["session_controller_kind"] = session_controller_kinds(true);
  for (const ApiRange& r : api_ranges()) ranges[r.name] = {{"minimum", r.minimum}, {"maximum", r.maximum}};
  for (ControllerKind k : kControllerKinds.values) kind_labels[kControllerKinds.name_of(k)] = controller_kind_label(k);
  if (plugins_loaded) kind_labels[controller_kind_name(ControllerKind::plugin)] = served_plugin_kind_label();
  json fault_labels = json::object();
  for (FaultSpec::Kind k : kFaultKinds.values) fault_labels[kFaultKinds.name_of(k)] = fault_kind_label(k);
  return {{"enums", enums}, {"ranges", ranges}, {"labels", {{"controller_kind", kind_labels}, {"fault_kind", fault_labels}}}};
}

json faults_to_json(const std::vector<runtime::FaultView>& faults) {
  json a = json::array();
  for (const runtime::FaultView& f : faults) {
    json j = fault_to_json(f.spec);
    j["kind"] = fault_kind_name(f.spec.kind);
    j["active"] = f.active;
    j["pending"] = f.pending;
    j["cancelled"] = f.cancelled;
    a.push_back(j);
  }
  return a;
}

json event_to_json(const runtime::RunnerEvent& e) {
  json j = {{"type", "event"}, {"seq", e.seq}, {"t", e.t}, {"kind", e.kind}, {"text", e.text}, {"id", e.id}};
  // The fields of its kind (server/INTERFACES.md, "Events").
  if (e.kind == "mode") {
    j["mode"] = e.mode;
    j["label"] = e.label;
  } else if (e.fault_kind) {
    j["fault_id"] = e.id;
    j["motor"] = e.motor;
    j["fault_kind"] = fault_kind_name(*e.fault_kind);
    j["from"] = e.from;
    j["to"] = finite_or_null(e.to);
  } else if (e.gains) {
    j["gains"] = gain_update_to_json(*e.gains);
  } else if (e.error) {
    j["error"] = error_entry(*e.error);
  } else if (e.kind == "diverged") {
    j["reason"] = e.reason;
  } else if (e.kind == "control") {
    j["action"] = e.action;
    if (e.action == "step") j["steps"] = e.steps;
  } else if (e.kind == "speed") {
    j["speed"] = e.speed ? json(*e.speed) : json("max");
  } else if (e.kind == "scenario") {
    j["scenario"] = e.scenario;
  }
  if (!e.run.empty()) j["run"] = e.run;
  return j;
}

json run_json(const runtime::RunView& r, bool brief) {
  json j = {{"name", r.name}, {"status", run_status_name(r.status.state)}, {"metrics", metrics_to_json(r.metrics)}};
  if (r.status.state == RunState::diverged) {
    j["reason"] = r.status.reason;
    j["diverged_at"] = r.status.t;
  }
  if (brief) return j;
  j["controller"] = controller_kind_name(r.controller.kind);
  j["steps"] = r.steps;
  j["sample"] = run_sample_json(r.sample);
  return j;
}

namespace {

json runs_json(const runtime::Snapshot& s, bool brief) {
  json list = json::array();
  for (const runtime::RunView& r : s.runs) list.push_back(run_json(r, brief));
  return list;
}

}  // namespace

json session_header_json(const runtime::Snapshot& s) {
  json j = {{"t", s.t},
          {"running", s.running},
          {"speed", s.max_speed ? json("max") : json(s.speed)},
          {"realtime_factor", s.realtime_factor},
          {"status", run_status_name(s.status.state)},
          {"mode", s.sample.mode + 1},
          {"healthy", s.sample.healthy_true},
          {"healthy_est", finite_or_null(s.sample.healthy_est)},
          {"steps", s.steps}};
  if (s.status.state == RunState::diverged) {
    j["reason"] = s.status.reason;
    j["diverged_at"] = s.status.t;
  }
  return j;
}

json brief_state_json(const runtime::Snapshot& s) {
  json j = session_header_json(s);
  j["runs"] = runs_json(s, true);
  return j;
}

json line_profile_json(const LineSpec& line) {
  json from = json::array(), to = json::array(), grade = json::array(), curvature = json::array(), tunnel = json::array(),
       limit = json::array(), names = json::array();
  for (const LineSection& sec : line.sections) {
    from.push_back(sec.from);
    to.push_back(sec.to);
    grade.push_back(sec.gradient_permille);
    curvature.push_back(sec.curvature);
    tunnel.push_back(sec.tunnel);
    limit.push_back(sec.speed_limit);
    names.push_back(sec.name);
  }
  json stations = json::array();
  for (const LineStation& st : line.stations) stations.push_back({{"name", st.name}, {"position", st.position}, {"dwell", st.dwell}});
  return {{"name", line.name},
          {"sections",
           {{"from", from}, {"to", to}, {"gradient_permille", grade}, {"curvature", curvature}, {"tunnel", tunnel},
            {"speed_limit", limit}, {"name", names}}},
          {"stations", stations}};
}

json state_to_json(const runtime::Snapshot& s, const LineSpec* line) {
  const Sample& p = s.sample;
  json sample = run_sample_json(p);
  sample.update({{"xm", p.p.xm}, {"vm", p.p.vm},     {"am", p.am},
                 {"z2", p.p.z2}, {"mode", p.mode + 1}, {"healthy", p.healthy_true}, {"dbar", p.dbar}});
  json forces = json::array();
  for (double f : p.motor_force) forces.push_back(f);
  sample["motor_force"] = forces;
  json xi = json::array(), xi_true = json::array();
  for (double v : p.xi) xi.push_back(v);
  for (double v : p.xi_true) xi_true.push_back(v);
  json estimates = {{"a", p.est.a},
                    {"b", p.est.b},
                    {"c", p.est.c},
                    {"vartheta", p.est.vartheta},
                    {"D", p.est.D},
                    {"rho", p.est.rho},
                    {"rho_true", finite_or_null(p.rho_true)},
                    {"healthy_est", finite_or_null(p.healthy_est)},
                    {"lambda", p.lambda},
                    {"xi", xi},
                    {"xi_true", xi_true}};
  json j = {{"t", s.t},
            {"epoch", epoch_of(s)},
            {"running", s.running},
            {"speed", s.max_speed ? json("max") : json(s.speed)},
            {"scenario", s.scenario},
            {"status", run_status_name(s.status.state)},
            {"sample", sample},
            {"estimates", estimates},
            {"faults", faults_to_json(s.faults)},
            {"gains", gains_to_json(s.controller, s.bounds)},
            {"realtime_factor", s.realtime_factor},
            {"steps", s.steps},
            {"duration", s.duration},
            {"motors", s.motors},
            {"output_every", s.output_every},
            {"modes", modes_json(s)},
            {"line", line ? line_profile_json(*line) : json(nullptr)},
            {"runs", runs_json(s, false)}};
  if (s.status.state == RunState::diverged) {
    j["reason"] = s.status.reason;
    j["diverged_at"] = s.status.t;
  }
  return j;
}

std::uint64_t epoch_of(const runtime::Snapshot& s) { return epoch_of(s.session); }

namespace {

/// Each visited field as "key":value of a JSON object, a comma before all but the object's first.
struct JsonFields {
  std::string& out;
  bool first;
  void key(const char* k) {
    if (!first) out += ',';
    first = false;
    out += '"';
    out += k;
    out += "\":";
  }
  void operator()(const char* k, bool v) {
    key(k);
    out += v ? "true" : "false";
  }
  void operator()(const char* k, double v) {
    key(k);
    append_number(out, v, 0);
  }
  void operator()(const char* k, std::size_t v) {
    key(k);
    out += std::to_string(v);
  }
  void operator()(const char* k, const std::string& v) {
    key(k);
    out += json(v).dump();
  }
};

/// The history's fields (history_fields.hpp) and the columns: a trace object's fields, after
/// others of the object unless `first`.
void append_history_fields(std::string& out, const runtime::HistoryColumns& h, int significant, bool first) {
  visit_history_fields(h, JsonFields{out, first});
  append_columns(out, h, significant);
}

/// {"name": NAME, ...the trace object's fields}: one run of a history answer.
void append_history_run(std::string& out, const runtime::RunHistory& run, int significant) {
  out += '{';
  visit_run_history_fields(run, JsonFields{out, true});
  append_columns(out, run.columns, significant);
  out += '}';
}

/// "epoch": E,"runs":[every run's trace object, named]: what a history answer holds after its type.
void append_histories(std::string& out, const runtime::SessionHistories& h, int significant) {
  out += "\"epoch\":" + std::to_string(epoch_of(h.session)) + ",\"runs\":[";
  for (std::size_t k = 0; k < h.runs.size(); ++k) {
    if (k) out += ',';
    append_history_run(out, h.runs[k], significant);
  }
  out += ']';
}

}  // namespace

std::string history_to_json(const runtime::HistoryColumns& h, int significant) {
  std::string out = "{";
  append_history_fields(out, h, significant, true);
  out += '}';
  return out;
}

std::string run_history_to_json(const runtime::RunHistoryRead& h, int significant) {
  std::string out = "{\"epoch\":" + std::to_string(epoch_of(h.session)) + ",\"name\":";
  out += json(h.session && h.run ? h.session->name(*h.run) : std::string()).dump();
  append_history_fields(out, h.columns, significant, false);
  out += '}';
  return out;
}

std::string histories_to_json(const runtime::SessionHistories& h, int significant) {
  std::string out = "{";
  append_histories(out, h, significant);
  out += '}';
  return out;
}

runtime::HistoryColumns rows_to_columns(const std::vector<LightSample>& rows, int xi) {
  runtime::HistoryColumns cols;
  cols.xi = xi;
  for (int k = 0; k < LightSample::channels(xi); ++k) {
    cols.c[k].reserve(rows.size());
    for (const LightSample& x : rows) cols.c[k].push_back(x.c[k]);
  }
  return cols;
}

SamplesMessage samples_message(const runtime::StreamBatch& b, const runtime::Snapshot& s, double wall_ms) {
  SamplesMessage m;
  m.seq = b.seq;
  m.skipped = b.skipped;
  m.wall_ms = wall_ms;
  m.epoch = epoch_of(s);
  m.state = session_header_json(s);
  m.columns.resize(s.runs.size());
  for (const runtime::RunView& r : s.runs) m.runs.push_back(run_json(r, true));
  // Rows of another load than the snapshot's would go out under its runs' names and statuses:
  // they are of a load the page no longer shows (or not yet), and its history covers them.
  if (!b.session || !s.session || b.session->epoch != s.session->epoch) return m;
  for (std::size_t k = 0; k < m.columns.size(); ++k) {
    const std::vector<LightSample>& rows = k == 0 ? b.samples : b.runs.at(k - 1);
    m.columns[k] = rows_to_columns(rows, xi_size(b.session->run_scenario(k).controller));
  }
  return m;
}

std::string batch_to_json(const SamplesMessage& m) {
  std::string out = "{\"type\":\"samples\",\"seq\":" + std::to_string(m.seq) + ",\"skipped\":" + std::to_string(m.skipped) +
                    ",\"wall\":";
  append_number(out, m.wall_ms, 0);
  out += ",\"epoch\":" + std::to_string(m.epoch) + ",\"state\":" + m.state.dump() + ",\"runs\":[";
  for (std::size_t k = 0; k < m.runs.size(); ++k) {
    if (k) out += ',';
    std::string run = m.runs[k].dump();
    run.pop_back();  // the run's columns go inside its object
    out += run;
    append_columns(out, m.columns[k], 7);
    out += '}';
  }
  out += "]}";
  return out;
}

std::string history_message(const runtime::SessionHistories& h) {
  std::string out = "{\"type\":\"history\",";
  append_histories(out, h, 7);
  out += '}';
  return out;
}

}  // namespace hstsim::codec
