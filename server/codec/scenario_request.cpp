#include "server/codec/scenario_request.hpp"

#include "server/codec/json_reader.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::codec {

namespace {

using nlohmann::json;

/// The line file's mistakes, each under --line: the flag is what the user typed.
LineSpec line_of_flag(const std::string& file) {
  try {
    return load_line_file(file, file);
  } catch (const Refusal& e) {
    std::vector<Error> errors;
    for (const Error& err : e.errors()) errors.push_back({err.kind, "--line", to_string(err)});
    throw Refusal(std::move(errors));
  }
}

/// A plugin controller's law opened (its library, or found by its name among a server's), and
/// the scenario checked again with what it declares (its form, its config, its parameters).
/// `run`: the comparison's run it is, for the messages.
void attach_plugin(Scenario& sc, const ScenarioRequest& req, const std::string& run) {
  PluginSpec& p = sc.controller.plugin;
  if (sc.controller.kind != ControllerKind::plugin || p.law) return;
  const std::string suffix = run.empty() ? "" : " (run " + run + ")";
  std::vector<Error> errors;
  const bool by_name = !p.name.empty() && p.library.empty();
  const PluginLoader& load = by_name ? req.named_plugins : req.plugins;
  if (!load && by_name) {
    errors.push_back({ErrorKind::invalid, "controller.plugin.name",
                      req.plugins ? "names a law that hstsim serve --controllers loaded; here name its file with plugin.library"
                                  : "names a law of hstsim serve --controllers: this server was started without any"});
  } else if (!load) {
    errors.push_back({ErrorKind::invalid, "controller.plugin.library",
                      req.named_plugins
                          ? "a server opens no library that a request names: name one of the laws it loaded with "
                            "plugin.name (GET /api/controllers)"
                          : "a plugin law is a library that runs inside the process with its rights: this server opens none "
                            "that a request names (start it with --controllers DIR, or run it with hstsim run, batch or "
                            "snapshot)"});
  } else {
    try {
      p.law = load(by_name ? p.name : p.library);
      errors = validate(sc);
    } catch (const Refusal& e) {
      errors = e.errors();
    }
  }
  if (errors.empty()) return;
  for (Error& err : errors) err.message += suffix;
  throw Refusal(std::move(errors));
}

void attach_plugins(LoadedScenario& loaded, const ScenarioRequest& req) {
  for (ComparedRun& r : loaded.compare) attach_plugin(r.scenario, req, r.name);
  attach_plugin(loaded.scenario, req, "");
}

bool any(const RunOverrides& o) { return o.dt || o.duration || o.output_every || o.controller; }

}  // namespace

LoadedScenario load_scenario_request(const ScenarioRequest& req) {
  json file = std::holds_alternative<std::string>(req.source) ? scenario_source_json(std::get<std::string>(req.source))
                                                              : std::get<json>(req.source);
  if (req.line_file) replace_line(file, line_of_flag(*req.line_file));

  LoadedScenario loaded;
  auto runs = compared_runs_from_json(file, req.compare, req.lines);
  refuse_controller_override(runs.has_value(), req.overrides.controller.has_value());
  if (runs) {
    file.erase("compare");
    loaded.compare = std::move(*runs);
  }
  loaded.scenario = scenario_from_json(file, req.lines);
  if (!any(req.overrides)) {
    attach_plugins(loaded, req);
    return loaded;
  }

  // Every run's mistakes at once; the base is checked after them (the runs differ from it only
  // in their controllers, so a base that fails has failed in every run already).
  std::vector<Error> errors;
  for (ComparedRun& r : loaded.compare) {
    try {
      apply_run_overrides(r.scenario, req.overrides);
    } catch (const Refusal& e) {
      for (Error err : e.errors()) {
        err.message += " (run " + r.name + ")";
        errors.push_back(std::move(err));
      }
    }
  }
  if (!errors.empty()) throw Refusal(std::move(errors));
  apply_run_overrides(loaded.scenario, req.overrides);
  attach_plugins(loaded, req);
  return loaded;
}

Scenario load_scenario(const std::string& file_or_preset) {
  ScenarioRequest request;
  request.source = file_or_preset;
  return load_scenario_request(request).scenario;
}

std::vector<ComparedRun> runs_of(LoadedScenario loaded) {
  if (!loaded.compare.empty()) return std::move(loaded.compare);
  return {{"", std::move(loaded.scenario)}};
}

}  // namespace hstsim::codec
