#pragma once
// A Python callable as a discrete plugin law (engine/plugin/hstsim_controller.h): a descriptor
// built in process rather than loaded from a library, so that the engine runs it through the one
// plugin path, exactly as a discrete C plugin. The simulation runs without the GIL; each call of
// the law takes it for the callback alone.

#include <pybind11/pybind11.h>

#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/plugin/hstsim_controller.h"

namespace hstsim::python {

namespace py = pybind11;

/// The law's descriptor (first member: the engine holds a pointer to it) and its callable.
/// `law(obs) -> nu0`, or with states `law(obs, state) -> (nu0, new_state)`: the state is then
/// hstsim's, as a C plugin's (a repeated step starts again from the stored state).
class PythonLaw {
 public:
  /// `name`: for messages and the run's name in a comparison.
  PythonLaw(py::object fn, std::string name, std::vector<double> initial_state);
  ~PythonLaw();
  PythonLaw(const PythonLaw&) = delete;
  PythonLaw& operator=(const PythonLaw&) = delete;

  /// The descriptor, keeping this law alive (PluginSpec::law).
  static std::shared_ptr<const hstsim_controller> descriptor(const std::shared_ptr<PythonLaw>& law);
  /// The library name a scenario names it by ("python/NAME"): what the plugin loader resolves.
  const std::string& library() const { return library_; }
  /// The controller.plugin.config that lets create() find this law again.
  std::string config() const;

  /// Re-raises in Python, with its traceback, the first exception the callable raised (the run
  /// stopped there), and forgets it. Call with the GIL held.
  void rethrow_error();

 private:
  static void* create(const char* config, int motors, double dt, double period, char* error, std::size_t size);
  static void destroy(void* self);
  static void initial_state(void* self, double* state);
  static void step(void* self, const hstsim_controller_input* in, double* state, double* command);
  void call(const hstsim_controller_input& in, double* state, double* command);

  hstsim_controller desc_{};
  py::object fn_;
  std::string name_, library_;
  std::vector<double> initial_;
  std::uint64_t id_ = 0;
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

/// The observation class handed to the callable (attributes named as hstsim_controller_input's
/// fields), registered on the module.
void bind_observation(py::module_& m);

}  // namespace hstsim::python
