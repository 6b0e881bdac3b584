#include "server/codec/plugin_catalog.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "engine/plugin/hstsim_controller.h"
#include "server/codec/comparison.hpp"
#include "server/codec/json_reader.hpp"

namespace hstsim::codec {

namespace {
constexpr const char* kFlag = "--controllers";
}

PluginCatalog PluginCatalog::from_directory(const std::string& dir, const PluginLoader& open) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Refusal(kFlag, dir + " is not a directory");
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".so" && e.is_regular_file(ec)) files.push_back(e.path().string());
  if (ec) throw Refusal(kFlag, dir + ": " + ec.message());
  if (files.empty()) throw Refusal(kFlag, dir + " holds no plugin library (*.so)");
  std::sort(files.begin(), files.end());
  PluginCatalog catalog;
  std::map<std::string, std::string> file_of;
  for (const std::string& file : files) {
    std::shared_ptr<const hstsim_controller> law;
    try {
      law = open(file);
    } catch (const Refusal& e) {
      throw Refusal(kFlag, e.errors().front().message);
    }
    const std::string name = law->name ? law->name : "";
    if (!valid_run_name(name))
      throw Refusal(kFlag, "\"" + file + "\" declares the name \"" + name +
                               "\": a law's name is 1 to 64 letters, digits, '_' or '-' (clients and runs are named by it)");
    if (auto [it, added] = file_of.emplace(name, file); !added)
      throw Refusal(kFlag, "\"" + file + "\" and \"" + it->second + "\" both declare the law \"" + name + "\"");
    catalog.laws_.emplace(name, std::move(law));
  }
  return catalog;
}

std::shared_ptr<const hstsim_controller> PluginCatalog::find(const std::string& name) const {
  if (const auto it = laws_.find(name); it != laws_.end()) return it->second;
  std::vector<std::string> names;
  for (const auto& [n, law] : laws_) names.push_back(n);
  throw Refusal("controller.plugin.name", "unknown plugin law \"" + name + "\" (this server offers " + join_names(names) +
                                              "; GET /api/controllers)");
}

PluginLoader PluginCatalog::loader() const {
  if (empty()) return {};
  return [this](const std::string& name) { return find(name); };
}

}  // namespace hstsim::codec
