// hstsim serve: the dashboard, the REST API and /ws on one port, around the root session's
// SimRunner and those clients create, all stepped by one pool of simulation threads.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>

#include "engine/runtime/sim_runner.hpp"
#include "engine/runtime/sim_scheduler.hpp"
#include "server/cli/cli_options.hpp"
#include "engine/plugin/plugin_library.hpp"
#include "server/codec/controller_choice.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/plugin_catalog.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/http/http_server.hpp"
#include "server/snapshot/render_service.hpp"

#ifndef HSTSIM_WEB_ROOT
#define HSTSIM_WEB_ROOT ""
#endif
#ifndef HSTSIM_LINES_DIR
#define HSTSIM_LINES_DIR ""
#endif

namespace hstsim::cli {

namespace {

/// --compare as a scenario's "compare" list: each a kind, or plugin:NAME, a law of --controllers
/// by the name it declares (a server opens no other library, not even one its own command line
/// names), its run named NAME.
nlohmann::json compare_list(const std::vector<std::string>& entries) {
  nlohmann::json list = nlohmann::json::array();
  for (const std::string& e : entries) {
    const codec::ControllerChoice c = codec::parse_controller_choice(e, "--compare");
    if (c.kind == ControllerKind::plugin)
      list.push_back({{"name", c.library}, {"kind", "plugin"}, {"plugin", {{"name", c.library}}}});
    else
      list.push_back(e);
  }
  return list;
}

bool names_a_plugin(const std::vector<std::string>& entries) {
  return std::any_of(entries.begin(), entries.end(), [](const std::string& e) { return e.rfind("plugin:", 0) == 0; });
}

}  // namespace

int serve_command(const ServeOptions& o) {
  // The plugin laws first: the scenario may name one of them.
  codec::PluginCatalog controllers;
  if (!o.controllers_dir.empty()) {
    try {
      controllers = codec::PluginCatalog::from_directory(o.controllers_dir, load_plugin_library);
    } catch (const Refusal& e) {
      std::fprintf(stderr, "hstsim serve: --controllers: %s\n", e.what());
      return 2;
    }
  }
  runtime::LoadScenario initial;
  try {
    // A comparison (the file's compare list, or --compare) is one run per controller.
    codec::ScenarioRequest request;
    if (names_a_plugin(o.compare)) {
      nlohmann::json file = codec::scenario_source_json(o.scenario);
      file["compare"] = compare_list(o.compare);
      request.source = std::move(file);
    } else {
      request.source = o.scenario;
      request.compare = o.compare;
    }
    request.named_plugins = controllers.loader();
    initial = codec::load_scenario_request(request);
  } catch (const Refusal& e) {
    // A law --compare names that --controllers did not load is the flag's mistake.
    const char* flag = names_a_plugin(o.compare) && e.path() == "controller.plugin.name" ? "--compare" : "--scenario";
    std::fprintf(stderr, "hstsim serve: %s: %s%s%s\n", flag, e.path() == "scenario" ? "" : e.path().c_str(),
                 e.path() == "scenario" ? "" : ": ", e.what());
    return 2;
  }
  std::string web_root = o.web_root.empty() ? std::string(HSTSIM_WEB_ROOT) : o.web_root;
  if (!web_root.empty() && !std::filesystem::is_directory(web_root)) {
    if (!o.web_root.empty()) {
      std::fprintf(stderr, "hstsim serve: --web-root: %s is not a directory\n", o.web_root.c_str());
      return 2;
    }
    std::fprintf(stderr, "hstsim serve: no dashboard files at %s (build the web target); serving the API only\n", web_root.c_str());
    web_root.clear();
  }

  std::string lines_dir = o.lines_dir.empty() ? std::string(HSTSIM_LINES_DIR) : o.lines_dir;
  if (!lines_dir.empty() && !std::filesystem::is_directory(lines_dir)) {
    if (!o.lines_dir.empty()) {
      std::fprintf(stderr, "hstsim serve: --lines: %s is not a directory\n", o.lines_dir.c_str());
      return 2;
    }
    lines_dir.clear();  // an installed binary without the source tree: no lines unless --lines
  }

  // Every session is a task of one pool (--sim-threads): a hundred paced sessions need no hundred
  // threads. Declared first, so that it outlives every runner on it.
  runtime::SimScheduler scheduler(o.sim_threads);
  runtime::RunnerOptions runner_options;
  runner_options.scheduler = &scheduler;
  // The root session's run (unless --no-root-session); a created session loads the same scenario
  // unless its creation names another.
  std::optional<runtime::SimRunner> runner;
  if (!o.no_root_session) runner.emplace(initial, runner_options);
  std::unique_ptr<http::SnapshotService> snapshots = snapshot::make_render_service();
  http::ServerOptions so;
  so.bind = o.bind;
  so.port = o.port;
  so.token = o.token;
  so.web_root = web_root;
  so.lines_dir = lines_dir;
  so.controllers = controllers;
  so.base_path = o.base_path;
  so.allow_origins = o.allow_origins;
  so.allow_hosts = o.allow_hosts;
  so.threads = o.threads;
  so.ws_max_message = o.ws_max_message;
  so.max_sessions = o.max_sessions;
  so.session_idle_timeout = std::chrono::seconds(o.session_idle_timeout_s);
  so.session_scenario = std::move(initial);
  so.session_runner = runner_options;
  so.instance = o.instance;
  try {
    http::HttpServer server(runner ? &*runner : nullptr, snapshots.get(), so);
    const std::string host = o.bind == "0.0.0.0" ? "127.0.0.1" : o.bind;
    const char* base = server.base_path().c_str();
    if (runner)
      std::printf("hstsim: serving %s on http://%s:%d%s (dashboard, REST %sapi, WebSocket %sws, Foxglove %sfoxglove)%s\n",
                  o.scenario.c_str(), host.c_str(), server.port(), base, base, base, base, o.token.empty() ? "" : "; token required");
    else
      std::printf("hstsim: serving sessions of %s on http://%s:%d%s (POST %sapi/sessions; no root session)%s\n",
                  o.scenario.c_str(), host.c_str(), server.port(), base, base, o.token.empty() ? "" : "; token required");
    std::fflush(stdout);
    server.run(true);
    if (runner) runner->stop();  // before the server goes: unanswered commands hold its connections
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hstsim serve: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace hstsim::cli
