#pragma once
// A controller named on a command line or in a "compare" list: a built-in kind ("adaptive",
// "fixed_gain", "pid") or a plugin law's library ("plugin:FILE.so"). One parser for every
// place that takes such a name (--controller, --compare, a scenario's "compare").

#include <nlohmann/json.hpp>
#include <string>

#include "engine/core/scenario.hpp"

namespace hstsim::codec {

struct ControllerChoice {
  ControllerKind kind = ControllerKind::adaptive;
  std::string library;  // kind plugin: the file after "plugin:"
};

/// Throws Refusal at `path` for a name that is neither a kind nor "plugin:FILE".
ControllerChoice parse_controller_choice(const std::string& name, const std::string& path);
/// The controller fields it sets, as a JSON merge patch of "controller".
nlohmann::json controller_patch(const ControllerChoice& choice);
/// Sets them on a controller.
void apply_controller_choice(const ControllerChoice& choice, ControllerSpec& controller);
/// The name of its run (its files, its metrics): the kind, or for a plugin the library's file
/// name without directory, "lib" and extension ("plugin:build/libsliding_mode.so" ->
/// "sliding_mode").
std::string choice_run_name(const ControllerChoice& choice);

}  // namespace hstsim::codec
