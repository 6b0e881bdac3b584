#include "server/codec/preset_library.hpp"

#include <stdexcept>

#include "server/codec/scenario_codec.hpp"
#include "server/codec/text_file.hpp"

namespace hstsim::codec {

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : detail::embedded_presets()) names.emplace_back(name);
  return names;
}

std::string_view preset_text(std::string_view name) {
  for (const auto& [n, text] : detail::embedded_presets())
    if (n == name) return text;
  return {};
}

std::string scenario_source_text(const std::string& file_or_preset) {
  if (std::string_view text = preset_text(file_or_preset); !text.empty()) return std::string(text);
  std::string text;
  try {
    text = read_text_file(file_or_preset);
  } catch (const std::runtime_error&) {
    // Not a file: for a name, the presets are what was meant.
    throw Refusal("scenario", "\"" + file_or_preset + "\" is neither a readable file nor a preset (" + join_names(preset_names()) + ")");
  }
  if (text.size() > 16 * 1024 * 1024) throw Refusal("scenario", "file larger than 16 MiB");
  return text;
}

nlohmann::json scenario_source_json(const std::string& file_or_preset) {
  nlohmann::json j = scenario_json_from_text(scenario_source_text(file_or_preset));
  if (preset_text(file_or_preset).empty()) inline_line(j, lines_beside(file_or_preset));  // the presets have no line
  return j;
}

}  // namespace hstsim::codec
