// GET /api/scenarios (the presets), GET and POST /api/scenario, GET /api/session/scenario,
// GET /api/lines (the line files a scenario may name).

#include "server/codec/api_codec.hpp"
#include "server/codec/comparison.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/http/api_handlers.hpp"
#include "server/http/live_session.hpp"

namespace hstsim::http {

using nlohmann::json;

void get_scenarios(const ServerContext& ctx, const ApiCall&, const Respond& respond) {
  json list = json::array();
  for (const std::string& n : codec::preset_names()) {
    const json preset = json::parse(codec::preset_text(n));
    list.push_back({{"name", n}, {"description", preset.value("description", "")}});
  }
  json body = {{"presets", list}};
  if (ctx.session) body["current"] = ctx.session->runner().latest()->scenario;  // none: no session here
  respond(json_response(200, body));
}

namespace {

/// A session as a scenario file: with a comparison, its runs in its "compare" list.
json session_json(const runtime::SimRunner::RecordedSession& s) {
  return s.compare.empty() ? codec::scenario_to_json(s.scenario) : codec::comparison_to_json(s.scenario, s.compare);
}

}  // namespace

void get_scenario(const ApiContext& ctx, const ApiCall&, const Respond& respond) {
  // The scenario as loaded, its own schedule included: posted back, it is the same run.
  respond(json_response(200, session_json(ctx.runner.loaded_session())));
}

void post_scenario(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  submit_command(ctx, codec::scenario_from_body(call.body, ctx.lines, ctx.plugins), 200, respond, false);
}

void get_lines(const ServerContext& ctx, const ApiCall&, const Respond& respond) {
  json list = json::array();
  if (!ctx.lines_dir.empty()) {
    const codec::LineResolver& lines = ctx.lines;
    for (const std::string& n : codec::line_file_names(ctx.lines_dir)) {
      json entry = {{"file", n}};
      try {
        const LineSpec l = lines(n);
        entry["name"] = l.name;
        entry["description"] = l.description;
        entry["length"] = l.sections.back().to - l.sections.front().from;
        json stations = json::array();
        for (const LineStation& st : l.stations) stations.push_back(st.name);
        entry["stations"] = stations;
      } catch (const Refusal& e) {  // listed, with why it cannot be loaded
        entry["error"] = to_string(e.error());
      }
      list.push_back(std::move(entry));
    }
  }
  respond(json_response(200, {{"lines", list}}));
}

void get_session_scenario(const ApiContext& ctx, const ApiCall&, const Respond& respond) {
  const runtime::SimRunner::RecordedSession s = ctx.runner.export_recorded_session();
  HttpResponse r{200, "application/json", session_json(s).dump(2), {}};
  r.headers.emplace_back("Content-Disposition", "attachment; filename=\"" + s.scenario.name + "-session.json\"");
  respond(r);
}

}  // namespace hstsim::http
