#include "server/python/python_law.hpp"

#include <nlohmann/json.hpp>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace hstsim::python {

namespace {

/// create() gets only the scenario's config text: it names the law by an id in this table.
/// Entries live exactly as long as their law.
std::mutex g_laws_mutex;
std::map<std::uint64_t, PythonLaw*> g_laws;
std::uint64_t g_next_id = 1;

constexpr const char* kConfigKey = "python_law";

}  // namespace

PythonLaw::PythonLaw(py::object fn, std::string name, std::vector<double> initial_state)
    : fn_(std::move(fn)), name_(std::move(name)), library_("python/" + name_), initial_(std::move(initial_state)) {
  {
    std::lock_guard<std::mutex> lock(g_laws_mutex);
    id_ = g_next_id++;
    g_laws[id_] = this;
  }
  desc_.abi_version = HSTSIM_CONTROLLER_ABI_VERSION;
  desc_.name = name_.c_str();
  desc_.form = HSTSIM_FORM_DISCRETE;
  desc_.command = HSTSIM_COMMAND_PER_MOTOR;
  desc_.n_states = static_cast<int>(initial_.size());
  desc_.create = &PythonLaw::create;
  desc_.destroy = &PythonLaw::destroy;
  desc_.initial_state = &PythonLaw::initial_state;
  desc_.step = &PythonLaw::step;
}

PythonLaw::~PythonLaw() {
  {
    std::lock_guard<std::mutex> lock(g_laws_mutex);
    g_laws.erase(id_);
  }
  // The last run may end on a thread without the GIL; the callable and a kept exception are
  // Python objects.
  py::gil_scoped_acquire gil;
  fn_ = py::object();
  error_ = nullptr;
}

std::shared_ptr<const hstsim_controller> PythonLaw::descriptor(const std::shared_ptr<PythonLaw>& law) {
  return std::shared_ptr<const hstsim_controller>(law, &law->desc_);
}

std::string PythonLaw::config() const { return nlohmann::json{{kConfigKey, id_}}.dump(); }

void* PythonLaw::create(const char* config, int, double, double, char* error, std::size_t size) {
  const nlohmann::json j = nlohmann::json::parse(config, nullptr, false);
  const nlohmann::json* id = j.is_object() && j.contains(kConfigKey) ? &j[kConfigKey] : nullptr;
  std::lock_guard<std::mutex> lock(g_laws_mutex);
  if (id && id->is_number_unsigned())
    if (auto it = g_laws.find(id->get<std::uint64_t>()); it != g_laws.end()) return it->second;
  std::snprintf(error, size, "a Python law is given as the callable itself (controller=my_law), not by a config");
  return nullptr;
}

// The instance is the law: it holds only its callable, the state is hstsim's.
void PythonLaw::destroy(void*) {}

void PythonLaw::initial_state(void* self, double* state) {
  const PythonLaw& law = *static_cast<PythonLaw*>(self);
  std::copy(law.initial_.begin(), law.initial_.end(), state);
}

void PythonLaw::step(void* self, const hstsim_controller_input* in, double* state, double* command) {
  static_cast<PythonLaw*>(self)->call(*in, state, command);
}

void PythonLaw::call(const hstsim_controller_input& in, double* state, double* command) {
  py::gil_scoped_acquire gil;
  // After an exception the run stops at this step (a NaN command: diverged); no further call.
  *command = std::numeric_limits<double>::quiet_NaN();
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    if (error_) return;
  }
  try {
    py::object obs = py::cast(in, py::return_value_policy::copy);
    if (initial_.empty()) {
      *command = fn_(obs).cast<double>();
      return;
    }
    py::list s(initial_.size());
    for (std::size_t i = 0; i < initial_.size(); ++i) s[i] = state[i];
    py::object result = fn_(obs, s);
    if (!py::isinstance<py::tuple>(result) || py::len(result) != 2) throw py::cast_error();
    py::tuple pair = py::reinterpret_borrow<py::tuple>(result);
    const std::vector<double> next = pair[1].cast<std::vector<double>>();
    if (next.size() != initial_.size())
      throw py::value_error("the law returned " + std::to_string(next.size()) + " states; it declared " +
                            std::to_string(initial_.size()));
    const double u = pair[0].cast<double>();
    std::copy(next.begin(), next.end(), state);
    *command = u;
  } catch (py::error_already_set&) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    error_ = std::current_exception();
  } catch (const py::cast_error&) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    try {
      throw py::type_error("the Python law \"" + name_ + "\" must return " +
                           (initial_.empty() ? std::string("a number (nu0, N)") : std::string("(nu0, new_state)")));
    } catch (...) {
      error_ = std::current_exception();
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    error_ = std::current_exception();
  }
}

void PythonLaw::rethrow_error() {
  std::exception_ptr e;
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    std::swap(e, error_);
  }
  if (e) std::rethrow_exception(e);
}

void bind_observation(py::module_& m) {
  py::class_<hstsim_controller_input>(m, "Observation",
                                      "What a law sees at one call (engine/plugin/hstsim_controller.h); SI units.")
      .def_readonly("t", &hstsim_controller_input::t)
      .def_readonly("dt", &hstsim_controller_input::dt)
      .def_readonly("stage", &hstsim_controller_input::stage)
      .def_readonly("motors", &hstsim_controller_input::motors)
      .def_readonly("x", &hstsim_controller_input::x)
      .def_readonly("v", &hstsim_controller_input::v)
      .def_readonly("xm", &hstsim_controller_input::xm)
      .def_readonly("vm", &hstsim_controller_input::vm)
      .def_readonly("am", &hstsim_controller_input::am)
      .def_readonly("mode", &hstsim_controller_input::mode)
      .def_readonly("mode_from", &hstsim_controller_input::mode_from)
      .def_readonly("next_mode_from", &hstsim_controller_input::next_mode_from)
      .def("__repr__", [](const hstsim_controller_input& in) {
        return "Observation(t=" + std::to_string(in.t) + ", x=" + std::to_string(in.x) + ", v=" + std::to_string(in.v) +
               ", xm=" + std::to_string(in.xm) + ", mode=" + std::to_string(in.mode) + ")";
      });
}

}  // namespace hstsim::python
