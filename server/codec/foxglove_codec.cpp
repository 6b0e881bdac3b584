#include "server/codec/foxglove_codec.hpp"

#include <cmath>

#include "hstsim_version.hpp"
#include "server/codec/api_codec.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/subprotocols.hpp"

namespace hstsim::codec::foxglove {

using nlohmann::json;

namespace {

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json number(const char* description) { return {{"type", "number"}, {"description", description}}; }
json nullable(const char* description) { return {{"type", {"number", "null"}}, {"description", description}}; }

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

}  // namespace

std::string pick_subprotocol(std::string_view offered) { return codec::pick_subprotocol(offered, kSubprotocols); }

json server_info(const std::string& session_id, const std::string& scenario) {
  return {{"op", "serverInfo"},
          {"name", std::string("hstsim ") + kVersion},
          {"capabilities", {"time", "parameters", "parametersSubscribe"}},
          {"metadata", {{"version", kVersion}, {"scenario", scenario}}},
          {"sessionId", session_id}};
}

json sample_schema() {
  json estimates = {
      {"type", "object"},
      {"description", "the controller's estimates (each null where the controller has none)"},
      {"properties",
       {{"rho", nullable("kg, the estimate of rho")},
        {"rho_true", nullable("kg, its true value")},
        {"healthy", nullable("1/rho_knu estimate: how many motors the controller believes healthy; null without failure compensation")},
        {"lambda", nullable("m/s^2, the disturbance bound in use (known, or its estimate)")},
        {"dbar", nullable("m/s^2, the disturbance per unit mass")},
        {"xi", {{"type", "array"}, {"items", {{"type", "number"}}}, {"description", "N, the failed-force estimates"}}}}},
      {"required", {"rho", "rho_true", "healthy", "lambda", "dbar", "xi"}}};
  json props = {{"t", number("s, simulated time")},
                {"e", number("m, position error x - x_m")},
                {"e_v", number("m/s, speed error v - v_m")},
                {"x", number("m, position")},
                {"x_m", number("m, the reference's position")},
                {"v", number("m/s, speed")},
                {"v_m", number("m/s, the reference's speed")},
                {"F", number("N, total traction force")},
                {"nu0", number("N, the per-motor command")},
                {"z2", nullable("m/s, the second backstepping error")},
                {"a_m", nullable("m/s^2, the reference's acceleration")},
                {"mode", number("the active mode, from 1")},
                {"healthy", number("motors following their command (the truth)")},
                {"V2", nullable("the Lyapunov function with the true parameters; null where undefined")},
                {"estimates", estimates}};
  json required = json::array();
  for (const char* k : {"t", "e", "e_v", "x", "x_m", "v", "v_m", "F", "nu0", "mode", "healthy", "estimates"}) required.push_back(k);
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", "hstsim.Sample"},
          {"description", "one sample of the live run (thinned to at most 64 per 1/30 s, keeping the peaks of e)"},
          {"type", "object"},
          {"properties", props},
          {"required", required}};
}

json run_sample_schema() {
  json props = {{"t", number("s, simulated time")},
                {"e", nullable("m, position error x - x_m; null once the run has ended")},
                {"e_v", nullable("m/s, speed error v - v_m; null once the run has ended")},
                {"F", nullable("N, total traction force; null once the run has ended")}};
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", "hstsim.RunSample"},
          {"description", "one sample of one run of a comparison, at the times of /hstsim/samples (why a run ended: "
                          "its diverged or finished event on /hstsim/events)"},
          {"type", "object"},
          {"properties", props},
          {"required", {"t", "e", "e_v", "F"}},
          {"additionalProperties", false}};
}

json event_schema() {
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", "hstsim.Event"},
          {"description", "something that happened in the run; the fields of each kind as in the /ws events"},
          {"type", "object"},
          {"properties",
           {{"seq", {{"type", "integer"}, {"description", "increasing"}}},
            {"t", number("s, simulated time")},
            {"kind", {{"type", "string"}, {"description", "mode, fault_injected, fault_start, fault_end, fault_repaired, gains, command_error, diverged, finished, control, speed, scenario"}}},
            {"text", {{"type", "string"}, {"description", "a sentence for a log"}}},
            {"id", {{"type", "integer"}, {"description", "the fault id of fault events, the 0-based mode index of mode events, else 0"}}}}},
          {"required", {"seq", "t", "kind", "text", "id"}}};
}

namespace {

json channel(std::uint32_t id, const std::string& topic, const char* schema_name, const json& schema) {
  return json{{"id", id}, {"topic", topic}, {"encoding", "json"}, {"schemaName", schema_name},
              {"schema", schema.dump()}, {"schemaEncoding", "jsonschema"}};
}

void add_run_channels(json& channels, const std::vector<RunChannel>& runs) {
  if (runs.empty()) return;
  const json schema = run_sample_schema();
  for (const RunChannel& r : runs) channels.push_back(channel(r.id, run_topic(r.run), "hstsim.RunSample", schema));
}

}  // namespace

std::string run_topic(const std::string& run) { return "/hstsim/runs/" + run + "/samples"; }

std::vector<std::string> channel_runs(const runtime::Snapshot& s) {
  std::vector<std::string> names;
  if (!s.session || !s.session->compared()) return names;
  for (const runtime::RunView& r : s.runs) names.push_back(r.name);
  return names;
}

json advertise(const std::vector<RunChannel>& runs) {
  json channels = {channel(kSampleChannel, kSampleTopic, "hstsim.Sample", sample_schema()),
                   channel(kEventChannel, kEventTopic, "hstsim.Event", event_schema())};
  add_run_channels(channels, runs);
  return {{"op", "advertise"}, {"channels", std::move(channels)}};
}

json advertise_runs(const std::vector<RunChannel>& runs) {
  json channels = json::array();
  add_run_channels(channels, runs);
  return {{"op", "advertise"}, {"channels", std::move(channels)}};
}

json unadvertise(const std::vector<std::uint32_t>& channel_ids) {
  return {{"op", "unadvertise"}, {"channelIds", channel_ids}};
}

std::string sample_payload(const LightSample& s, int xi) {
  using C = LightSample;
  json xs = json::array();
  for (int k = 0; k < xi && k < C::kMaxXi; ++k) xs.push_back(number_or_null(s.c[C::xi0 + k]));
  const json j = {{"t", s.c[C::t]},
                  {"e", s.c[C::e]},
                  {"e_v", s.c[C::ev]},
                  {"x", s.c[C::x]},
                  {"x_m", s.c[C::xm]},
                  {"v", s.c[C::v]},
                  {"v_m", s.c[C::vm]},
                  {"F", s.c[C::F]},
                  {"nu0", s.c[C::nu0]},
                  {"z2", number_or_null(s.c[C::z2])},
                  {"a_m", number_or_null(s.c[C::am])},
                  {"mode", s.c[C::mode]},
                  {"healthy", s.c[C::healthy]},
                  {"V2", number_or_null(s.c[C::v2])},
                  {"estimates",
                   {{"rho", number_or_null(s.c[C::rho_h])},
                    {"rho_true", number_or_null(s.c[C::rho_true])},
                    {"healthy", number_or_null(s.c[C::healthy_est])},
                    {"lambda", number_or_null(s.c[C::lambda])},
                    {"dbar", number_or_null(s.c[C::dbar])},
                    {"xi", xs}}}};
  // Invalid UTF-8 cannot occur (numbers only); NaN in a required field would dump as null.
  return j.dump();
}

std::string run_sample_payload(const LightSample& s) {
  using C = LightSample;
  return json{{"t", s.c[C::t]}, {"e", number_or_null(s.c[C::e])}, {"e_v", number_or_null(s.c[C::ev])},
              {"F", number_or_null(s.c[C::F])}}
      .dump();
}

std::uint64_t time_ns(double t_s) {
  if (!(t_s > 0.0)) return 0;
  return static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

std::string message_data(std::uint32_t subscription, std::uint64_t log_time_ns, std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back('\x01');
  put_u32(out, subscription);
  put_u64(out, log_time_ns);
  out.append(payload);
  return out;
}

std::string time_message(std::uint64_t now_ns) {
  std::string out;
  out.reserve(9);
  out.push_back('\x02');
  put_u64(out, now_ns);
  return out;
}

json status(Level level, const std::string& message) {
  return {{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}};
}

json parameter_values(const json& gains, const std::vector<std::string>& names, const std::string& id) {
  json params = json::array();
  auto add = [&](const std::string& name, const json& value) {
    json p = {{"name", name}, {"value", value}};
    if (value.is_number()) p["type"] = "float64";
    params.push_back(std::move(p));
  };
  if (names.empty()) {
    for (const auto& [name, value] : gains.items()) add(name, value);
  } else {
    for (const std::string& name : names)
      if (auto it = gains.find(name); it != gains.end()) add(name, *it);
  }
  json out = {{"op", "parameterValues"}, {"parameters", params}};
  if (!id.empty()) out["id"] = id;
  return out;
}

json gains_body_from_parameters(const json& parameters) {
  if (!parameters.is_array()) throw Refusal("parameters", "must be an array of {name, value}");
  json body = json::object();
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const json& p = parameters[i];
    const std::string where = "parameters[" + std::to_string(i) + "]";
    if (!p.is_object() || !p.contains("name") || !p["name"].is_string())
      throw Refusal(where + ".name", "is required: the name of a gain");
    const std::string name = p["name"].get<std::string>();
    if (!p.contains("value") || p["value"].is_null())
      throw Refusal(where + ".value", "is required: a gain (" + name + ") cannot be deleted");
    body[name] = p["value"];
  }
  return body;
}

}  // namespace hstsim::codec::foxglove
