#include "engine/core/plugin_law.hpp"

#include <cmath>
#include <stdexcept>

#include "engine/core/scenario.hpp"

namespace hstsim {

namespace {

/// create() with a zeroed error buffer; the instance or NULL, the law's reason in `why`.
void* create_instance(const hstsim_controller& law, const ControllerSpec& c, int motors, double dt, std::string& why) {
  char buf[HSTSIM_CONTROLLER_ERROR_SIZE] = {};
  void* self = law.create(c.plugin.config.c_str(), motors, dt, plugin_period(c, dt), buf, sizeof buf);
  buf[sizeof buf - 1] = '\0';
  why = buf[0] ? buf : "refused without a reason";
  return self;
}

}  // namespace

double plugin_period(const ControllerSpec& c, double dt) {
  if (c.plugin.law && c.plugin.law->form == HSTSIM_FORM_DISCRETE) return c.period.value_or(dt);
  return dt;
}

std::vector<Error> check_plugin(const ControllerSpec& c, int motors, double dt) {
  std::vector<Error> errors;
  auto fail = [&](const std::string& path, std::string message) {
    errors.push_back({ErrorKind::invalid, path, std::move(message)});
  };
  if (c.kind != ControllerKind::plugin) {
    if (c.period) fail("period", "is the period of a discrete plugin law: only with kind plugin");
    return errors;
  }
  if (c.sampling != SamplingKind::continuous)
    fail("sampling", "applies to the built-in laws; a plugin law samples by its own form (discrete: controller.period)");
  if (c.plugin.library.empty()) fail("plugin.library", "is required with kind plugin: the file of the law");
  const hstsim_controller* law = c.plugin.law.get();
  if (!law) return errors;  // checked again once a loader has opened it
  if (law->form == HSTSIM_FORM_DISCRETE) {
    if (c.period) {
      const double ratio = *c.period / dt;
      if (!(std::isfinite(*c.period) && *c.period > 0.0))
        fail("period", "must be > 0");
      else if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1.0)
        fail("period", "must be a whole multiple of dt (" + std::to_string(dt) + " s): the law is called on the step grid");
    }
  } else if (c.period) {
    fail("period", "the law \"" + std::string(law->name ? law->name : "?") +
                       "\" is continuous (evaluated in every RK4 stage): period applies to the discrete form only");
  }
  if (!errors.empty()) return errors;
  std::string why;
  if (void* self = create_instance(*law, c, motors, dt, why)) {
    law->destroy(self);
  } else {
    fail("plugin.config", "refused by the law \"" + std::string(law->name ? law->name : "?") + "\": " + why);
  }
  return errors;
}

PluginInstance::PluginInstance(const ControllerSpec& c, int motors, double dt) : law_(c.plugin.law.get()) {
  if (!law_) throw std::runtime_error("controller.plugin.library \"" + c.plugin.library + "\" was not loaded");
  std::string why;
  self_ = create_instance(*law_, c, motors, dt, why);
  if (!self_) throw std::runtime_error("the plugin law refused its config at the start of the run: " + why);
}

PluginInstance::~PluginInstance() {
  if (self_) law_->destroy(self_);
}

}  // namespace hstsim
