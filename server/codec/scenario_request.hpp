#pragma once
// "Load this scenario, with its line, its comparison and the overrides": what hstsim run,
// snapshot, serve and batch and POST /api/scenario each ask for, read by one function so that
// the same input is loaded, and refused, with the same words wherever it comes from.

#include <nlohmann/json.hpp>
#include <functional>
#include <memory>

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/runtime/runner_command.hpp"
#include "server/codec/comparison.hpp"
#include "server/codec/line_codec.hpp"
#include "server/codec/run_overrides.hpp"

namespace hstsim::codec {

/// Opens a plugin law's library; throws Refusal naming controller.plugin.library.
using PluginLoader = std::function<std::shared_ptr<const hstsim_controller>(const std::string& library)>;

struct ScenarioRequest {
  /// A preset name or a scenario file (scenario_source_json: a file's `"line": NAME` is read
  /// beside it), or the scenario object itself (a REST body, a campaign's sample; `{}` is the
  /// default scenario).
  std::variant<std::string, nlohmann::json> source = nlohmann::json::object();
  /// --line: a line file that replaces the scenario's line, modes, reference and duration
  /// (replace_line); its mistakes are named --line.
  std::optional<std::string> line_file;
  /// --compare: controller kinds that replace the file's "compare" list.
  std::vector<std::string> compare;
  /// Applied to every run; a comparison refuses --controller.
  RunOverrides overrides;
  /// How a `"line": NAME` of an object source is read (the server's lines directory; none:
  /// refused, naming the field).
  LineResolver lines;
  /// How a plugin controller's library is opened (hstsim run, batch, snapshot:
  /// load_plugin_library). None: a plugin controller is refused, naming
  /// controller.plugin.library: a server opens no library a client names.
  PluginLoader plugins;
  /// How a law named by controller.plugin.name is found (hstsim serve --controllers:
  /// PluginCatalog). None: such a name is refused, naming controller.plugin.name.
  PluginLoader named_plugins;
};

/// The loaded scenario: `scenario` alone, or with `compare` the runs of a comparison, `scenario`
/// being the base they share. The type the live session loads.
using LoadedScenario = runtime::LoadScenario;

/// Reads the source, drives it over the line, makes the comparison's runs and applies the
/// overrides. Throws Refusal with every mistake found at the first stage that has any; an
/// override's mistake in a comparison names the run ("--dt: must be > 0 (run pid)").
LoadedScenario load_scenario_request(const ScenarioRequest& request);

/// A preset by name, else a scenario file by path, as load_scenario_request loads it without
/// flags: the scenario alone (a comparison's base). Throws Refusal ("scenario" for a name that is
/// neither, the field's path for a bad file). A file's `"line": "name"` is read beside it.
Scenario load_scenario(const std::string& file_or_preset);

/// What runs: the comparison's runs, or the one scenario as a run named "".
std::vector<ComparedRun> runs_of(LoadedScenario loaded);

}  // namespace hstsim::codec
