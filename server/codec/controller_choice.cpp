#include "server/codec/controller_choice.hpp"

#include "engine/core/enum_names.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::codec {

namespace {
constexpr std::string_view kPluginPrefix = "plugin:";
}

ControllerChoice parse_controller_choice(const std::string& name, const std::string& path) {
  ControllerChoice c;
  if (name.rfind(kPluginPrefix, 0) == 0) {
    c.kind = ControllerKind::plugin;
    c.library = name.substr(kPluginPrefix.size());
    if (c.library.empty()) throw Refusal(path, "\"plugin:\" must name the law's library, e.g. plugin:build/libmine.so");
    return c;
  }
  if (const std::optional<ControllerKind> k = kControllerKinds.value_of(name)) {
    c.kind = *k;
    return c;
  }
  throw Refusal(path, kControllerKinds.unknown(name) + ", or plugin:FILE.so (a control law in a C library)");
}

nlohmann::json controller_patch(const ControllerChoice& c) {
  nlohmann::json patch = {{"kind", controller_kind_name(c.kind)}};
  if (c.kind == ControllerKind::plugin) patch["plugin"] = {{"library", c.library}};
  return patch;
}

void apply_controller_choice(const ControllerChoice& c, ControllerSpec& controller) {
  controller.kind = c.kind;
  if (c.kind == ControllerKind::plugin) controller.plugin.library = c.library;
}

std::string choice_run_name(const ControllerChoice& c) {
  if (c.kind != ControllerKind::plugin) return controller_kind_name(c.kind);
  std::string stem = c.library.substr(c.library.find_last_of('/') + 1);
  stem = stem.substr(0, stem.find('.'));
  if (stem.rfind("lib", 0) == 0 && stem.size() > 3) stem = stem.substr(3);
  return stem;
}

}  // namespace hstsim::codec
