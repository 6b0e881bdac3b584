#pragma once
// Controllers side by side: a scenario file with "compare" is one run per entry, each the
// scenario with only its controller changed (server/INTERFACES.md, "Comparing controllers").
// Each run is an ordinary Scenario that the engine runs alone, so that a controller's trajectory
// in a comparison is bit for bit the one it has when run by itself.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "engine/core/scenario.hpp"

namespace hstsim::codec {

struct ComparedRun {
  std::string name;   // the entry's name, or its controller kind; [A-Za-z0-9_-]+, unique
  Scenario scenario;  // the base scenario with this entry's controller
};

/// The runs of a scenario object with a "compare" list; entries are a controller kind
/// ("pid": as --controller pid does) or an object of controller fields merged over the
/// scenario's "controller" (JSON merge patch), with an optional "name". `compare`, when given,
/// replaces the file's list (the --compare option: kind names). Without either, nullopt: the
/// scenario is not a comparison. Throws CodecError with every mistake; an entry's are named
/// compare[i].field.
std::optional<std::vector<ComparedRun>> compared_runs_from_json(const nlohmann::json& j,
                                                                const std::vector<std::string>& compare = {});

/// A comparison names its controllers itself, so a --controller override beside it is refused
/// (hstsim run and hstsim batch alike). Throws CodecError naming --controller.
void refuse_controller_override(bool comparison, bool controller_given);

/// The name a run that is not a comparison carries in results rows: its controller's kind as
/// written in the scenario object ("" if it has none, as a scenario that fails to parse may).
std::string single_run_name(const nlohmann::json& scenario);

}  // namespace hstsim::codec
