#pragma once
// Opens a plugin law's shared library (engine/plugin/hstsim_controller.h) and checks its
// descriptor: the one place that calls dlopen. The engine gets only the descriptor, kept alive
// with its library by the shared_ptr (PluginSpec::law).

#include <memory>
#include <string>

struct hstsim_controller;

namespace hstsim {

/// The library's descriptor. Throws hstsim::Refusal at "controller.plugin.library" for a file
/// that cannot be opened, without the entry point hstsim_controller_v1, of an ABI version this
/// hstsim does not read (1 and 2 it does), or with an inconsistent descriptor. A relative path is opened from the current
/// directory (never searched for on the library path).
std::shared_ptr<const hstsim_controller> load_plugin_library(const std::string& path);

}  // namespace hstsim
