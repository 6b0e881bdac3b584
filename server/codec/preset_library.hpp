#pragma once
// The scenario presets shipped under assets/scenarios/, embedded in the binary at build time.

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/core/scenario.hpp"

namespace hstsim::codec {

namespace detail {
const std::vector<std::pair<std::string_view, std::string_view>>& embedded_presets();
}

std::vector<std::string> preset_names();
/// The preset's JSON text, or empty if there is no such preset.
std::string_view preset_text(std::string_view name);

/// The JSON of scenario_source_text, a file's `"line": "name"` read beside the file and put inline
/// (inline_line), so that the object stands alone. Throws Refusal.
nlohmann::json scenario_source_json(const std::string& file_or_preset);
/// The text scenario_source_json reads: the preset's, else the file's (at most 16 MiB). Throws Refusal
/// at "scenario".
std::string scenario_source_text(const std::string& file_or_preset);

}  // namespace hstsim::codec
