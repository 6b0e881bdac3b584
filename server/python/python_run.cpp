#include "server/python/python_run.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cctype>
#include <chrono>

#include "engine/plugin/plugin_library.hpp"
#include "engine/runtime/headless_run.hpp"
#include "server/codec/controller_choice.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/run_status.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/codec/trace_mat.hpp"

namespace hstsim::python {

namespace {

using nlohmann::json;

/// One run's result, as Python sees it.
struct RunResult {
  std::string name;
  std::string status;
  py::dict trace;    // column name (trace.csv's header) -> numpy array
  py::object metrics;  // metrics.json's object
};

/// A name the comparison accepts ([A-Za-z0-9_-]+): the callable's __name__ without the rest.
std::string law_name(const py::handle& fn) {
  std::string raw = py::hasattr(fn, "__name__") ? py::str(fn.attr("__name__")).cast<std::string>() : "";
  std::string name;
  for (char ch : raw)
    if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-') name += ch;
  return name.empty() ? "python" : name;
}

std::vector<double> initial_states(const py::object& states) {
  if (states.is_none()) return {};
  std::vector<double> s = states.cast<std::vector<double>>();
  if (s.size() > HSTSIM_CONTROLLER_MAX_STATES)
    throw Refusal("states", "at most " + std::to_string(HSTSIM_CONTROLLER_MAX_STATES) + " states");
  return s;
}

/// The controller fields that make `law` the controller (a merge patch of "controller").
json law_patch(const PythonLaw& law, const std::optional<double>& period) {
  json patch = {{"kind", "plugin"}, {"plugin", {{"library", law.library()}, {"config", json::parse(law.config())}}}};
  if (period) patch["period"] = *period;
  return patch;
}

bool is_callable(const py::object& o) { return !o.is_none() && !py::isinstance<py::str>(o) && PyCallable_Check(o.ptr()); }

}  // namespace

void PreparedRuns::rethrow_law_errors() const {
  for (const auto& law : laws) law->rethrow_error();
}

py::object to_python(const json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

json from_python(const py::handle& o) {
  return json::parse(py::module_::import("json").attr("dumps")(o).cast<std::string>());
}

PreparedRuns prepare_runs(const RunArguments& a) {
  PreparedRuns out;
  codec::ScenarioRequest req;
  req.line_file = a.line;
  req.overrides.dt = a.dt;
  req.overrides.duration = a.duration;
  req.overrides.output_every = a.output_every;

  const bool callable = is_callable(a.controller);
  if (!a.controller.is_none() && !callable) {
    if (!py::isinstance<py::str>(a.controller))
      throw Refusal("controller", "a kind (adaptive, fixed_gain, pid), plugin:FILE.so or a Python callable");
    req.overrides.controller = a.controller.cast<std::string>();
  }
  // What is not an override of `hstsim run` is written into the scenario object itself.
  const bool patched = callable || a.period || !a.compare.is_none();
  if (py::isinstance<py::dict>(a.scenario)) {
    req.source = from_python(a.scenario);
  } else {
    const std::string source = py::str(py::module_::import("os").attr("fspath")(a.scenario)).cast<std::string>();
    if (patched) req.source = codec::scenario_source_json(source);
    else req.source = source;
  }
  if (patched) {
    json& file = std::get<json>(req.source);
    if (!file.is_object()) throw Refusal("", "a scenario is a JSON object");
    if (callable) {
      codec::refuse_controller_override(file.contains("compare") || !a.compare.is_none(), true);
      out.laws.push_back(std::make_shared<PythonLaw>(a.controller, law_name(a.controller), initial_states(a.states)));
      file["controller"].merge_patch(law_patch(*out.laws.back(), a.period));
    } else if (a.period && a.compare.is_none()) {
      // A period is a discrete plugin's: the controller and its period go in together (the file
      // is validated before the overrides, with its own controller).
      if (req.overrides.controller) {
        codec::refuse_controller_override(file.contains("compare"), true);
        file["controller"].merge_patch(
            codec::controller_patch(codec::parse_controller_choice(*req.overrides.controller, "--controller")));
        req.overrides.controller.reset();
      }
      file["controller"]["period"] = *a.period;
    }
    if (!a.compare.is_none()) {
      json list = json::array();
      for (const py::handle entry : a.compare) {
        const py::object e = py::reinterpret_borrow<py::object>(entry);
        if (is_callable(e)) {
          out.laws.push_back(std::make_shared<PythonLaw>(e, law_name(e), initial_states(a.states)));
          json patch = law_patch(*out.laws.back(), a.period);
          patch["name"] = law_name(e);
          list.push_back(std::move(patch));
        } else if (py::isinstance<py::str>(e)) {
          list.push_back(e.cast<std::string>());
        } else {
          throw Refusal("compare", "each entry is a kind, plugin:FILE.so or a Python callable");
        }
      }
      file["compare"] = std::move(list);
    }
  }
  std::vector<std::shared_ptr<PythonLaw>> laws = out.laws;
  req.plugins = [laws](const std::string& library) {
    for (const auto& law : laws)
      if (law->library() == library) return PythonLaw::descriptor(law);
    return load_plugin_library(library);
  };
  codec::LoadedScenario loaded = codec::load_scenario_request(req);
  out.comparison = !loaded.compare.empty();
  out.runs = codec::runs_of(std::move(loaded));
  return out;
}

py::object run_prepared(const PreparedRuns& p, std::uint64_t every_steps) {
  std::vector<RunResult> results;
  for (const codec::ComparedRun& r : p.runs) {
    const Scenario& sc = r.scenario;
    codec::TraceTable table(xi_size(sc.controller));
    runtime::HeadlessRun run;
    double wall = 0.0;
    {
      py::gil_scoped_release nogil;
      const auto t0 = std::chrono::steady_clock::now();
      run = runtime::run_headless_rows(sc, [&](const LightSample& row, const Simulation&) { table.append(row); },
                                       {every_steps});
      wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    p.rethrow_law_errors();
    RunResult res;
    res.name = r.name;
    res.status = codec::run_status_name(run.status.state);
    for (std::size_t k = 0; k < table.columns.size(); ++k) {
      const std::vector<double>& c = table.columns[k];
      py::array_t<double> a(static_cast<py::ssize_t>(c.size()));
      std::copy(c.begin(), c.end(), a.mutable_data());
      res.trace[LightSample::name(static_cast<int>(k))] = std::move(a);
    }
    res.metrics = to_python(codec::run_report_to_json(sc, run, wall));
    results.push_back(std::move(res));
  }
  if (!p.comparison) return py::cast(std::move(results.front()));
  py::dict by_name;
  for (RunResult& r : results) {
    const py::str name(r.name);
    by_name[name] = py::cast(std::move(r));
  }
  return by_name;
}

void bind_run(py::module_& m) {
  py::class_<RunResult>(m, "RunResult", "One run: its trace (trace.csv's columns as numpy arrays) and metrics.json")
      .def_readonly("name", &RunResult::name, "the run's name in a comparison, '' alone")
      .def_readonly("status", &RunResult::status, "finished or diverged")
      .def_readonly("trace", &RunResult::trace, "column name -> numpy array, the values of trace.csv")
      .def_readonly("metrics", &RunResult::metrics, "metrics.json's object")
      .def("__repr__", [](const RunResult& r) {
        return "RunResult(name='" + r.name + "', status='" + r.status + "', rows=" +
               std::to_string(r.trace.contains("t") ? py::len(r.trace["t"]) : 0) + ")";
      });

  auto run = [](py::object scenario, std::optional<double> duration, std::optional<double> dt,
                std::optional<double> output_every, py::object controller, std::optional<double> period,
                py::object states, std::optional<std::string> line, std::uint64_t every_steps, py::object compare) {
    RunArguments a{scenario, dt, duration, output_every, controller, period, states, compare, line, every_steps};
    return run_prepared(prepare_runs(a), every_steps);
  };
  m.def("run", run, py::arg("scenario"), py::kw_only(), py::arg("duration") = py::none(), py::arg("dt") = py::none(),
        py::arg("output_every") = py::none(), py::arg("controller") = py::none(), py::arg("period") = py::none(),
        py::arg("states") = py::none(), py::arg("line") = py::none(), py::arg("every_steps") = 0,
        py::arg("compare") = py::none(),
        "Runs a scenario (preset name, file or dict) as `hstsim run` does; a RunResult, or for a "
        "comparison a dict name -> RunResult. controller: a kind, 'plugin:FILE.so' or a callable "
        "law(obs) -> nu0 called every `period` s (with states=[...]: law(obs, state) -> (nu0, state)).");
  m.def(
      "compare",
      [run](py::object scenario, py::object controllers, std::optional<double> duration, std::optional<double> dt,
            std::optional<double> output_every, std::optional<double> period, py::object states,
            std::optional<std::string> line, std::uint64_t every_steps) {
        py::object result = run(scenario, duration, dt, output_every, py::none(), period, states, line, every_steps,
                                controllers);
        return result;
      },
      py::arg("scenario"), py::arg("controllers"), py::kw_only(), py::arg("duration") = py::none(),
      py::arg("dt") = py::none(), py::arg("output_every") = py::none(), py::arg("period") = py::none(),
      py::arg("states") = py::none(), py::arg("line") = py::none(), py::arg("every_steps") = 0,
      "`hstsim run --compare`: one run per controller (kinds, 'plugin:FILE.so', callables), each "
      "exactly as alone; a dict name -> RunResult.");
}

}  // namespace hstsim::python
