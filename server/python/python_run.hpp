#pragma once
// hstsim.run / hstsim.compare / hstsim.Simulation's loading: the Python arguments turned into a
// codec::ScenarioRequest (the one loader of hstsim run, batch, snapshot and serve), a Python
// callable controller made a discrete plugin law (python_law.hpp), and a run's trace and
// metrics handed back as numpy arrays and a dict.

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/codec/comparison.hpp"
#include "server/python/python_law.hpp"

namespace hstsim::python {

namespace py = pybind11;

/// The options of `hstsim run` that a call takes, as keyword arguments.
struct RunArguments {
  py::object scenario;                 // preset name, file path (str or os.PathLike) or dict
  std::optional<double> dt, duration, output_every;
  py::object controller = py::none();  // a kind, "plugin:FILE.so", or a callable
  std::optional<double> period;        // s, the discrete law's period (controller.period)
  py::object states = py::none();      // a callable's initial states (its state is then hstsim's)
  py::object compare = py::none();     // a list of controllers (kinds, plugin:FILE, callables)
  std::optional<std::string> line;     // --line
  std::uint64_t every_steps = 0;       // --every-steps
};

/// The loaded runs and the Python laws they call (kept alive with them).
struct PreparedRuns {
  std::vector<codec::ComparedRun> runs;
  bool comparison = false;
  std::vector<std::shared_ptr<PythonLaw>> laws;
  /// Re-raises the first exception one of the laws raised (call with the GIL held).
  void rethrow_law_errors() const;
};

/// Loads as `hstsim run` does; throws Refusal (ValueError in Python) with every mistake. Call
/// with the GIL held.
PreparedRuns prepare_runs(const RunArguments& a);

/// Every run of `p`, without the GIL; the results as Python objects: one RunResult, or for a
/// comparison a dict name -> RunResult in the order of the list.
py::object run_prepared(const PreparedRuns& p, std::uint64_t every_steps);

/// Python dict/list of a JSON value (through the json module: exact for doubles).
py::object to_python(const nlohmann::json& j);
/// JSON of a Python dict/list.
nlohmann::json from_python(const py::handle& o);

void bind_run(py::module_& m);

}  // namespace hstsim::python
