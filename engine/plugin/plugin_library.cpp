#include "engine/plugin/plugin_library.hpp"

#include <dlfcn.h>

#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>

#include "engine/core/error.hpp"
#include "engine/core/simulation.hpp"
#include "engine/plugin/hstsim_controller.h"

namespace hstsim {

namespace {

constexpr const char* kField = "controller.plugin.library";

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw Refusal(kField, "\"" + path + "\": " + why);
}

bool identifier(const char* name) {
  const std::size_t n = std::strlen(name);
  if (n == 0 || n > HSTSIM_CONTROLLER_DIAGNOSTIC_NAME_MAX || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (!(std::isalnum(static_cast<unsigned char>(name[i])) || name[i] == '_')) return false;
  return true;
}

/// Why the diagnostic channels cannot be recorded, or "". Their names become trace columns
/// (diag_<name>), so they must be usable as such in every export.
std::string diagnostics_problem(const hstsim_controller& d) {
  if (d.n_diagnostics < 0 || d.n_diagnostics > HSTSIM_CONTROLLER_MAX_DIAGNOSTICS)
    return "declares " + std::to_string(d.n_diagnostics) + " diagnostic channels: 0.." +
           std::to_string(HSTSIM_CONTROLLER_MAX_DIAGNOSTICS);
  if (d.n_diagnostics > 0 && (!d.diagnostic_names || !d.diagnostics))
    return "declares diagnostic channels without their diagnostic_names or diagnostics function";
  for (int i = 0; i < d.n_diagnostics; ++i) {
    const char* name = d.diagnostic_names[i];
    const std::string which = "diagnostic channel " + std::to_string(i);
    if (!name || !*name) return which + " has no name";
    const std::string quoted = which + " \"" + name + "\"";
    if (!identifier(name))
      return quoted + ": a name is a C identifier ([A-Za-z_][A-Za-z0-9_]*) of at most " +
             std::to_string(HSTSIM_CONTROLLER_DIAGNOSTIC_NAME_MAX) + " characters";
    for (int j = 0; j < i; ++j)
      if (d.diagnostic_names[j] && std::strcmp(d.diagnostic_names[j], name) == 0)
        return quoted + " repeats the name of channel " + std::to_string(j);
    for (int k = 0; k < LightSample::diag0; ++k)
      if (std::strcmp(LightSample::name(k), name) == 0) return quoted + " has the name of a trace column";
  }
  return "";
}

/// Why the descriptor cannot be used, or "".
std::string descriptor_problem(const hstsim_controller& d) {
  if (d.form != HSTSIM_FORM_CONTINUOUS && d.form != HSTSIM_FORM_DISCRETE)
    return "declares form " + std::to_string(d.form) + ": HSTSIM_FORM_CONTINUOUS or HSTSIM_FORM_DISCRETE";
  if (d.command != HSTSIM_COMMAND_PER_MOTOR && d.command != HSTSIM_COMMAND_TOTAL_FORCE)
    return "declares command " + std::to_string(d.command) + ": HSTSIM_COMMAND_PER_MOTOR or HSTSIM_COMMAND_TOTAL_FORCE";
  if (d.n_states < 0 || d.n_states > HSTSIM_CONTROLLER_MAX_STATES)
    return "declares " + std::to_string(d.n_states) + " states: 0.." + std::to_string(HSTSIM_CONTROLLER_MAX_STATES);
  if (!d.create || !d.destroy) return "has no create or destroy function";
  if (d.n_states > 0 && !d.initial_state) return "declares states but no initial_state function";
  if (d.form == HSTSIM_FORM_CONTINUOUS && !d.derivatives) return "is continuous but has no derivatives function";
  if (d.form == HSTSIM_FORM_DISCRETE && !d.step) return "is discrete but has no step function";
  if (d.n_params < 0 || (d.n_params > 0 && (!d.params || !d.set_param)))
    return "declares parameters without their table or set_param";
  for (int i = 0; i < d.n_params; ++i) {
    const hstsim_controller_param& p = d.params[i];
    if (!p.name || !(p.min <= p.default_value && p.default_value <= p.max))
      return "parameter " + std::to_string(i) + " needs a name and min <= default <= max";
  }
  return diagnostics_problem(d);
}

}  // namespace

std::shared_ptr<const hstsim_controller> load_plugin_library(const std::string& path) {
  if (path.empty()) refuse(path, "no file named");
  // dlopen searches the library path for a name without a slash: name the file itself.
  const std::string file = path.find('/') == std::string::npos ? "./" + path : path;
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    refuse(path, std::string("cannot be loaded: ") + (why ? why : "unknown reason"));
  }
  auto close = [](void* h) { dlclose(h); };
  std::shared_ptr<void> library(handle, close);
  void* entry = dlsym(handle, HSTSIM_CONTROLLER_ENTRY);
  if (!entry) refuse(path, std::string("exports no ") + HSTSIM_CONTROLLER_ENTRY + "(): not an hstsim controller plugin");
  const hstsim_controller* d = reinterpret_cast<hstsim_controller_entry>(entry)();
  if (!d) refuse(path, std::string(HSTSIM_CONTROLLER_ENTRY) + "() returned NULL");
  // The version first: it says how much of the descriptor there is to read.
  const int version = d->abi_version;
  if (version < HSTSIM_CONTROLLER_ABI_OLDEST || version > HSTSIM_CONTROLLER_ABI_VERSION)
    refuse(path, "speaks plugin ABI version " + std::to_string(version) + "; this hstsim speaks versions " +
                     std::to_string(HSTSIM_CONTROLLER_ABI_OLDEST) + ".." + std::to_string(HSTSIM_CONTROLLER_ABI_VERSION) +
                     " (rebuild it against this engine/plugin/hstsim_controller.h)");
  // The descriptor, owning the library: closed when the last run that uses it has ended. A
  // version 1 descriptor ends before the diagnostic channels: its fields are copied into a whole
  // one, the rest left zero.
  std::shared_ptr<const hstsim_controller> law(library, d);
  if (version == 1) {
    struct Upgraded {
      std::shared_ptr<void> library;
      hstsim_controller descriptor{};
    };
    auto up = std::make_shared<Upgraded>();
    up->library = library;
    std::memcpy(&up->descriptor, d, offsetof(hstsim_controller, n_diagnostics));
    law = std::shared_ptr<const hstsim_controller>(up, &up->descriptor);
  }
  if (const std::string problem = descriptor_problem(*law); !problem.empty()) refuse(path, problem);
  return law;
}

}  // namespace hstsim
