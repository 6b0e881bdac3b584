#pragma once
// The plugin laws hstsim serve offers (--controllers DIR): every library of the directory,
// opened and checked at start, keyed by the name its descriptor declares. A client names a law
// only by that name (controller.plugin.name); the server never opens a file a request names.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "server/codec/scenario_request.hpp"

namespace hstsim::codec {

class PluginCatalog {
 public:
  PluginCatalog() = default;
  /// Opens every "*.so" file of `dir` with `open` (load_plugin_library). Throws Refusal naming
  /// --controllers for a directory that is missing or holds no library, for a library `open`
  /// refuses (its file and why), for a law whose name cannot name a run, and for two libraries
  /// that declare the same name.
  static PluginCatalog from_directory(const std::string& dir, const PluginLoader& open);

  bool empty() const { return laws_.empty(); }
  /// The laws by name, in name order.
  const std::map<std::string, std::shared_ptr<const hstsim_controller>>& laws() const { return laws_; }
  /// A law by name; throws Refusal naming controller.plugin.name for a name it does not hold.
  std::shared_ptr<const hstsim_controller> find(const std::string& name) const;
  /// find() as a loader of ScenarioRequest::named_plugins; none when empty.
  PluginLoader loader() const;

 private:
  std::map<std::string, std::shared_ptr<const hstsim_controller>> laws_;
};

}  // namespace hstsim::codec
