// The hstsim Python module: run, compare (python_run.cpp), batch (python_batch.cpp), a Python callable as the law
// (python_law.cpp), and Simulation, a run stepped under program control with the server's
// commands (faults, gains) parsed by the server's codec, refused with its words.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>

#include "engine/core/error.hpp"
#include "engine/core/simulation.hpp"
#include "server/codec/api_codec.hpp"
#include "server/codec/run_status.hpp"
#include "server/python/python_batch.hpp"
#include "server/python/python_run.hpp"
#include "hstsim_version.hpp"

namespace hstsim::python {

namespace {

/// One run stepped from Python: the loaded scenario, its laws and the engine's Simulation.
class PySimulation {
 public:
  explicit PySimulation(const RunArguments& a) : prepared_(prepare_runs(a)) {
    if (prepared_.comparison)
      throw Refusal("compare", "a Simulation steps one run: use hstsim.compare for a comparison");
    sim_ = std::make_unique<Simulation>(prepared_.runs.front().scenario);
  }

  std::uint64_t step(std::uint64_t n) {
    std::uint64_t done = 0;
    {
      py::gil_scoped_release nogil;
      done = sim_->advance(n);
    }
    prepared_.rethrow_law_errors();
    return done;
  }

  py::dict state() const {
    LightSample s;
    sim_->light_sample(s);
    py::dict d;
    for (int k = 0; k < LightSample::channels(xi_size(sim_->controller())); ++k) d[LightSample::name(k)] = s.c[k];
    d["status"] = codec::run_status_name(sim_->status().state);
    d["reason"] = sim_->status().reason;
    d["steps"] = sim_->steps();
    return d;
  }

  /// POST /api/faults's body as keyword arguments; the fault's id.
  int inject_fault(const py::kwargs& body) {
    runtime::RunnerCommand c = codec::fault_from_body(from_python(body));
    Command& command = std::get<Command>(c);
    if (auto* inj = std::get_if<InjectFault>(&command); inj && std::isnan(inj->fault.from)) inj->fault.from = sim_->time();
    const int id = sim_->next_fault_id();
    apply(command);
    return std::holds_alternative<InjectFault>(command) ? id : 0;
  }

  void repair_fault(int id) {
    if (id < 1) throw Refusal("fault_id", "must be a positive integer");
    apply(Command{RepairFault{id}});
  }

  /// POST /api/gains's body as keyword arguments.
  void set_gains(const py::kwargs& body) {
    runtime::RunnerCommand c = codec::gains_from_body(from_python(body), sim_->controller());
    apply(std::get<Command>(c));
  }

  py::object gains() const { return to_python(codec::gains_to_json(sim_->controller(), sim_->bounds())); }
  double time() const { return sim_->time(); }
  bool done() const { return sim_->done(); }

 private:
  void apply(const Command& c) {
    if (std::optional<Error> err = sim_->apply(c)) throw Refusal({std::move(*err)});
  }

  PreparedRuns prepared_;
  std::unique_ptr<Simulation> sim_;
};

/// A Refusal's errors, one line each as the CLI prints them ("field: message").
std::string refusal_text(const Refusal& e) {
  std::string text;
  for (const Error& err : e.errors()) text += (text.empty() ? "" : "\n") + to_string(err);
  return text;
}

}  // namespace

}  // namespace hstsim::python

PYBIND11_MODULE(hstsim, m) {
  namespace py = pybind11;
  using namespace hstsim::python;
  m.doc() = "hstsim: high-speed-train position tracking under faults (see the README, 'Your own controller').";
  m.attr("__version__") = hstsim::kVersion;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hstsim::Refusal& e) {
      PyErr_SetString(PyExc_ValueError, refusal_text(e).c_str());
    }
  });
  bind_observation(m);
  bind_run(m);
  bind_batch(m);
  py::class_<PySimulation>(m, "Simulation", "A run stepped under program control, with the server's commands.")
      .def(py::init([](py::object scenario, std::optional<double> duration, std::optional<double> dt,
                       std::optional<double> output_every, py::object controller, std::optional<double> period,
                       py::object states, std::optional<std::string> line) {
             return std::make_unique<PySimulation>(RunArguments{scenario, dt, duration, output_every, controller,
                                                                period, states, py::none(), line, 0});
           }),
           py::arg("scenario"), py::kw_only(), py::arg("duration") = py::none(), py::arg("dt") = py::none(),
           py::arg("output_every") = py::none(), py::arg("controller") = py::none(), py::arg("period") = py::none(),
           py::arg("states") = py::none(), py::arg("line") = py::none())
      .def("step", &PySimulation::step, py::arg("n") = 1,
           "Takes up to n integrator steps (fewer at the end); the number taken. Runs without the GIL.")
      .def_property_readonly("state", &PySimulation::state, "the trace row at the current point, status, steps")
      .def_property_readonly("t", &PySimulation::time)
      .def_property_readonly("done", &PySimulation::done)
      .def_property_readonly("gains", &PySimulation::gains, "GET /api/gains's object")
      .def("inject_fault", &PySimulation::inject_fault,
           "POST /api/faults's fields (motor, kind, from, to, ...); from defaults to now. The fault's id.")
      .def("repair_fault", &PySimulation::repair_fault, py::arg("fault_id"))
      .def("set_gains", &PySimulation::set_gains, "POST /api/gains's fields (kp=..., gamma_a=..., switching=...)");
}
