#pragma once
// A user control law loaded from a C library (engine/plugin/hstsim_controller.h), as the engine
// uses it: what validate() checks of the loaded descriptor, and the instance one run owns. The
// engine calls the descriptor's functions; it never opens a file (engine/plugin/plugin_library
// does, outside it).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/plugin/hstsim_controller.h"

namespace hstsim {

struct ControllerSpec;

/// The period of a plugin law's calls: controller.period for the discrete form (unset: dt), dt
/// for the continuous form.
double plugin_period(const ControllerSpec& c, double dt);

/// The mistakes of a plugin controller, paths under "controller": no law named (plugin.library
/// or plugin.name), a period that is not a whole multiple of dt, a config the law refuses (its
/// own words, under plugin.config), a parameter it does not declare, out of its range or refused
/// by its set_param (under plugin.params.NAME). Empty for another kind.
std::vector<Error> check_plugin(const ControllerSpec& c, int motors, double dt);

/// The flat name of the law's declared parameter `index` in live gain updates (REST, WebSocket,
/// Foxglove): "plugin.LAW.PARAM", e.g. "plugin.pid.kp".
std::string plugin_gain_name(const hstsim_controller& law, int index);
/// The declared parameter of that flat name (or, `flat` false, of that declared name), or -1.
int plugin_param_index(const hstsim_controller& law, const std::string& name, bool flat);
/// A declared parameter's value in `c`: plugin.params, else its declared default.
double plugin_param_value(const ControllerSpec& c, int index);
/// Why `value` cannot be the parameter `index`'s (not finite, outside [min, max]), or nullopt.
std::optional<std::string> plugin_param_range_error(const hstsim_controller& law, int index, double value);

/// One run's instance of a plugin law: created with the run, destroyed with it. Move-only.
class PluginInstance {
 public:
  PluginInstance() = default;
  /// Throws std::runtime_error when create() refuses (validate() has asked it already).
  PluginInstance(const ControllerSpec& c, int motors, double dt);
  PluginInstance(PluginInstance&& o) noexcept : law_(o.law_), self_(o.self_) { o.self_ = nullptr; }
  PluginInstance& operator=(PluginInstance&&) = delete;
  PluginInstance(const PluginInstance&) = delete;
  ~PluginInstance();

  const hstsim_controller* law() const { return law_; }
  /// Sets declared parameters (flat names, as in a GainUpdate; the law's own, unknown ones are
  /// skipped) with set_param(). When the law refuses one, those set before it get back the
  /// values they had in `before` and the refusal is returned, naming the flat name.
  std::optional<Error> set_params(const ControllerSpec& before, const std::map<std::string, double>& changes);
  /// Gives the declared parameters named in `changes` back their values in `c` (their keys only
  /// are read), as set_params() does after a refusal.
  void restore_params(const ControllerSpec& c, const std::map<std::string, double>& changes);
  void* self() const { return self_; }
  explicit operator bool() const { return self_ != nullptr; }

 private:
  const hstsim_controller* law_ = nullptr;
  void* self_ = nullptr;
};

}  // namespace hstsim
