#pragma once
// The scenario file format of server/INTERFACES.md <-> hstsim::Scenario. Reading is strict (types,
// unknown fields) and ends with the engine's semantic validate(); every error names its field.

#include <nlohmann/json.hpp>

#include <string>

#include "engine/core/scenario.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/line_codec.hpp"

namespace hstsim::codec {

/// Parses and validates; throws Refusal naming the first offending field. A line given by
/// name (`"line": "x.json"`) is read by `lines` (none: refused, naming the field); a line
/// scenario's modes and reference are then made from the line (apply_line).
Scenario scenario_from_json(const nlohmann::json& j, const LineResolver& lines = {});
/// Parses text (JSON syntax errors are reported with path "" and the parser's position).
Scenario scenario_from_text(const std::string& text, const LineResolver& lines = {});
/// The JSON of a scenario file's text; a syntax error is a Refusal as scenario_from_text's.
nlohmann::json scenario_json_from_text(const std::string& text);

/// The complete scenario (every field explicit), readable back by scenario_from_json. A line
/// scenario is written with its line inline and line.base as its one mode, not the modes and
/// reference the line made, so that reading it back gives the same Scenario.
nlohmann::json scenario_to_json(const Scenario& sc);

/// "adaptive", "fixed_gain", "pid" (throws Refusal at `path` for anything else), and back.
ControllerKind controller_kind(const std::string& name, const std::string& path);
const char* controller_kind_name(ControllerKind kind);

Signal signal_from_json(const nlohmann::json& j, const std::string& path);
nlohmann::json signal_to_json(const Signal& s);

/// Commands with the REST/WebSocket bodies (the "op" already known). `now` is the simulated time
/// a fault without "at" starts at. Throws Refusal.
Command fault_command_from_json(ObjectReader& r, double now);
Command repair_command_from_json(ObjectReader& r);
GainUpdate gain_update_from_json(ObjectReader& r);
/// The names and values a gain update sets, {"r2": 2.5, "switching": "sat"}.
nlohmann::json gain_update_to_json(const GainUpdate& u);

/// The body of a command, as the schedule and the session export write it.
nlohmann::json command_to_json(const Command& c);
nlohmann::json fault_to_json(const FaultSpec& f);

}  // namespace hstsim::codec
