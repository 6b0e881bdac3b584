#pragma once
// A user control law loaded from a C library (engine/plugin/hstsim_controller.h), as the engine
// uses it: what validate() checks of the loaded descriptor, and the instance one run owns. The
// engine calls the descriptor's functions; it never opens a file (engine/plugin/plugin_library
// does, outside it).

#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/plugin/hstsim_controller.h"

namespace hstsim {

struct ControllerSpec;

/// The period of a plugin law's calls: controller.period for the discrete form (unset: dt), dt
/// for the continuous form.
double plugin_period(const ControllerSpec& c, double dt);

/// The mistakes of a plugin controller, paths under "controller": a library not loaded, a
/// period that is not a whole multiple of dt, too many states, a config the law refuses (its
/// own words, under plugin.config). Empty for another kind.
std::vector<Error> check_plugin(const ControllerSpec& c, int motors, double dt);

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
  void* self() const { return self_; }
  explicit operator bool() const { return self_ != nullptr; }

 private:
  const hstsim_controller* law_ = nullptr;
  void* self_ = nullptr;
};

}  // namespace hstsim
