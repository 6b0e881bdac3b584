#include "engine/core/plugin_law.hpp"

#include <cmath>
#include <stdexcept>

#include "engine/core/field_checker.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim {

namespace {

const char* law_name(const hstsim_controller& law) { return law.name ? law.name : "?"; }

/// create() with a zeroed error buffer; the instance or NULL, the law's reason in `why`.
void* create_instance(const hstsim_controller& law, const ControllerSpec& c, int motors, double dt, std::string& why) {
  char buf[HSTSIM_CONTROLLER_ERROR_SIZE] = {};
  void* self = law.create(c.plugin.config.c_str(), motors, dt, plugin_period(c, dt), buf, sizeof buf);
  buf[sizeof buf - 1] = '\0';
  why = buf[0] ? buf : "refused without a reason";
  return self;
}

/// The scenario's parameter values handed to a new instance; the first the law refuses, or "".
std::string set_initial_params(const hstsim_controller& law, void* self, const PluginSpec& p) {
  for (const auto& [name, value] : p.params) {
    const int i = plugin_param_index(law, name, false);
    if (i >= 0 && law.set_param(self, i, value) != 0) return name;
  }
  return "";
}

std::string refused_by(const hstsim_controller& law, double value) {
  return "refused by the law \"" + std::string(law_name(law)) + "\" (its set_param rejected " + format_number(value) + ")";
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
  if (c.plugin.library.empty() && c.plugin.name.empty())
    fail("plugin.library", "is required with kind plugin: the file of the law (a server: plugin.name, a law it loaded)");
  if (!c.plugin.library.empty() && !c.plugin.name.empty())
    fail("plugin.name", "names a law a server loaded; plugin.library names a file: give one of them");
  const hstsim_controller* law = c.plugin.law.get();
  if (!law) return errors;  // checked again once a loader has opened it
  for (const auto& [name, value] : c.plugin.params) {
    const int i = plugin_param_index(*law, name, false);
    if (i < 0) {
      std::string declared;
      for (int k = 0; k < law->n_params; ++k) declared += (k ? ", " : "") + std::string(law->params[k].name);
      fail("plugin.params." + name, "is no parameter the law \"" + std::string(law_name(*law)) + "\" declares (" +
                                        (declared.empty() ? "it declares none" : declared) + ")");
    } else if (auto e = plugin_param_range_error(*law, i, value)) {
      fail("plugin.params." + name, *e);
    }
  }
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
    if (const std::string refused = set_initial_params(*law, self, c.plugin); !refused.empty())
      fail("plugin.params." + refused, refused_by(*law, c.plugin.params.at(refused)));
    law->destroy(self);
  } else {
    fail("plugin.config", "refused by the law \"" + std::string(law->name ? law->name : "?") + "\": " + why);
  }
  return errors;
}

PluginInstance::PluginInstance(const ControllerSpec& c, int motors, double dt) : law_(c.plugin.law.get()) {
  if (!law_) throw std::runtime_error("the plugin law \"" + c.plugin.library + c.plugin.name + "\" was not loaded");
  std::string why;
  self_ = create_instance(*law_, c, motors, dt, why);
  if (!self_) throw std::runtime_error("the plugin law refused its config at the start of the run: " + why);
  if (const std::string refused = set_initial_params(*law_, self_, c.plugin); !refused.empty())
    throw std::runtime_error("the plugin law refused its parameter " + refused + " at the start of the run");
}

std::optional<Error> PluginInstance::set_params(const ControllerSpec& before, const std::map<std::string, double>& changes) {
  std::vector<int> done;
  for (const auto& [flat, value] : changes) {
    const int i = plugin_param_index(*law_, flat, true);
    if (i < 0) continue;
    if (law_->set_param(self_, i, value) == 0) {
      done.push_back(i);
      continue;
    }
    for (int k : done) law_->set_param(self_, k, plugin_param_value(before, k));
    return Error{ErrorKind::invalid, flat, refused_by(*law_, value)};
  }
  return std::nullopt;
}

void PluginInstance::restore_params(const ControllerSpec& c, const std::map<std::string, double>& changes) {
  for (const auto& change : changes) {
    const int i = plugin_param_index(*law_, change.first, true);
    if (i >= 0) law_->set_param(self_, i, plugin_param_value(c, i));
  }
}

std::string plugin_gain_name(const hstsim_controller& law, int index) {
  return "plugin." + std::string(law_name(law)) + "." + law.params[index].name;
}

int plugin_param_index(const hstsim_controller& law, const std::string& name, bool flat) {
  for (int i = 0; i < law.n_params; ++i)
    if ((flat ? plugin_gain_name(law, i) : std::string(law.params[i].name)) == name) return i;
  return -1;
}

double plugin_param_value(const ControllerSpec& c, int index) {
  const hstsim_controller_param& p = c.plugin.law->params[index];
  const auto it = c.plugin.params.find(p.name);
  return it != c.plugin.params.end() ? it->second : p.default_value;
}

std::optional<std::string> plugin_param_range_error(const hstsim_controller& law, int index, double value) {
  const hstsim_controller_param& p = law.params[index];
  if (!std::isfinite(value)) return "must be a finite number";
  if (!(value >= p.min && value <= p.max))
    return "must be within " + format_number(p.min) + " .. " + format_number(p.max) + " (the range the law \"" +
           law_name(law) + "\" declares)";
  return std::nullopt;
}

PluginInstance::~PluginInstance() {
  if (self_) law_->destroy(self_);
}

}  // namespace hstsim
