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
#include "engine/runtime/runner_command.hpp"
#include "server/codec/line_codec.hpp"

namespace hstsim::codec {

/// One run of a comparison: the entry's name (or its controller kind) and the base scenario with
/// this entry's controller. The same type the live session loads.
using ComparedRun = runtime::CompareRun;

/// The runs of a scenario object with a "compare" list; entries are a controller kind
/// ("pid": as --controller pid does) or an object of controller fields merged over the
/// scenario's "controller" (JSON merge patch), with an optional "name". `compare`, when given,
/// replaces the file's list (the --compare option: kind names). Without either, nullopt: the
/// scenario is not a comparison. Throws Refusal with every mistake; an entry's are named
/// compare[i].field. A `"line": NAME` is read by `lines` (as scenario_from_json).
std::optional<std::vector<ComparedRun>> compared_runs_from_json(const nlohmann::json& j,
                                                                const std::vector<std::string>& compare = {},
                                                                const LineResolver& lines = {});

/// A comparison as a scenario file that compared_runs_from_json reads back into exactly `runs`:
/// `base` complete (scenario_to_json) with a "compare" list whose entries are each run's name and
/// complete controller (settings a run leaves unset written as null, so that the merge over
/// base's controller unsets them). The runs must be `base` with only their controllers changed.
nlohmann::json comparison_to_json(const Scenario& base, const std::vector<ComparedRun>& runs);

/// Whether `name` may name a run (its files): 1 to 64 letters, digits, '_' or '-'.
bool valid_run_name(const std::string& name);

/// A comparison names its controllers itself, so a --controller override beside it is refused
/// (hstsim run and hstsim batch alike). Throws Refusal naming --controller.
void refuse_controller_override(bool comparison, bool controller_given);

/// The name a run that is not a comparison carries in results rows: its controller's kind as
/// written in the scenario object ("" if it has none, as a scenario that fails to parse may).
std::string single_run_name(const nlohmann::json& scenario);

}  // namespace hstsim::codec
