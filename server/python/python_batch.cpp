#include "server/python/python_batch.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "engine/plugin/plugin_library.hpp"
#include "server/python/python_run.hpp"
#include "server/study/campaign.hpp"
#include "server/study/campaign_directory.hpp"
#include "server/study/campaign_flags.hpp"
#include "server/study/campaign_spec.hpp"
#include "server/study/results_file.hpp"
#include "server/study/results_table.hpp"

namespace hstsim::python {

namespace {

namespace fs = std::filesystem;

/// A finished campaign, as Python sees it.
struct BatchResult {
  py::dict results;   // results.csv's columns: numbers as float64 arrays (empty cells nan), text as str arrays
  py::object summary; // summary.json's object
  std::string directory;  // where it was written ('' for a temporary directory, removed)
  std::vector<std::string> warnings;
  std::uint64_t runs_not_finished = 0;
};

/// A fresh directory under the system's temporary one.
std::string temporary_directory() {
  std::string pattern = (fs::temp_directory_path() / "hstsim-batch-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary directory for the campaign");
  return pattern;
}

py::dict read_results(const study::Campaign& c, const std::string& path) {
  study::ResultsReader in(path);
  const std::vector<std::string> names = study::split_csv_line(in.header());
  const std::vector<study::ColumnKind> kinds = study::results_column_kinds(c.column_kinds());
  std::vector<bool> text;
  for (study::ColumnKind k : kinds) text.push_back(k == study::ColumnKind::text);
  if (text.size() != names.size()) throw std::runtime_error(path + ": its columns are not this campaign's");
  std::vector<std::vector<double>> numbers(names.size());
  std::vector<py::list> words(names.size());
  std::string row;
  while (in.next(row)) {
    const std::vector<std::string> f = study::split_csv_line(row);
    if (f.size() != names.size()) throw std::runtime_error(path + ": a row has " + std::to_string(f.size()) + " fields");
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (text[k]) words[k].append(py::str(f[k]));
      else numbers[k].push_back(f[k].empty() ? std::nan("") : std::strtod(f[k].c_str(), nullptr));
    }
  }
  const py::module_ np = py::module_::import("numpy");
  py::dict out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (text[k]) {
      out[py::str(names[k])] = np.attr("array")(words[k], py::arg("dtype") = "str");
    } else {
      py::array_t<double> a(static_cast<py::ssize_t>(numbers[k].size()));
      std::copy(numbers[k].begin(), numbers[k].end(), a.mutable_data());
      out[py::str(names[k])] = std::move(a);
    }
  }
  return out;
}

BatchResult run_batch(const study::CampaignFlags& flags, std::optional<int> jobs, std::optional<std::string> out) {
  const study::CampaignSpec spec = study::campaign_spec_of(flags, load_plugin_library);
  const study::Campaign campaign(spec, load_plugin_library);
  study::BatchOptions o;
  o.jobs = jobs ? *jobs : py::len(py::module_::import("os").attr("sched_getaffinity")(0));
  if (o.jobs < 1) throw Refusal("jobs", "must be at least 1");
  o.plugins = load_plugin_library;
  o.plots.none_because = "hstsim.batch draws none (hstsim batch does)";
  const std::string dir = out ? *out : temporary_directory();
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code ec;
      if (!dir.empty()) fs::remove_all(dir, ec);
    }
  } cleanup{out ? "" : dir};
  study::BatchResult r;
  {
    py::gil_scoped_release nogil;
    r = study::start_campaign(campaign, study::Shard{}, dir, o);
  }
  if (!r.error.empty()) throw std::runtime_error(r.error);
  if (!r.finished) throw std::runtime_error("the campaign did not finish");
  BatchResult res;
  res.results = read_results(campaign, (fs::path(dir) / "results.csv").string());
  res.summary = to_python(study::read_json_file((fs::path(dir) / "summary.json").string(), dir, "has no summary.json"));
  res.directory = out ? *out : "";
  res.warnings = r.warnings;
  res.runs_not_finished = r.runs_not_finished;
  return res;
}

}  // namespace

void bind_batch(py::module_& m) {
  py::class_<BatchResult>(m, "BatchResult", "A campaign: results.csv's columns as numpy arrays and summary.json")
      .def_readonly("results", &BatchResult::results,
                    "column name -> numpy array, one entry per results.csv row: numbers as float64 (empty "
                    "cells nan), controller, status, message and drawn words as str")
      .def_readonly("summary", &BatchResult::summary, "summary.json's object")
      .def_readonly("directory", &BatchResult::directory, "the campaign directory (out), '' when none was kept")
      .def_readonly("warnings", &BatchResult::warnings)
      .def_readonly("runs_not_finished", &BatchResult::runs_not_finished, "rows diverged, invalid or failed")
      .def("__repr__", [](const BatchResult& r) {
        return "BatchResult(rows=" + std::to_string(r.results.contains("sample") ? py::len(r.results["sample"]) : 0) +
               ", runs_not_finished=" + std::to_string(r.runs_not_finished) + ")";
      });
  m.def(
      "batch",
      [](std::optional<std::string> scenario, std::optional<std::string> spec, std::vector<std::string> vary,
         std::optional<std::uint64_t> samples, std::optional<std::uint64_t> seed, std::optional<double> dt,
         std::optional<double> duration, std::optional<std::string> controller, std::vector<std::string> compare,
         std::optional<int> worst, std::optional<std::string> rank_by, std::vector<std::string> formats,
         std::optional<std::string> mat_version, std::optional<int> jobs, std::optional<std::string> out) {
        study::CampaignFlags f;
        f.scenario = scenario.value_or("");
        f.spec = spec.value_or("");
        f.vary = std::move(vary);
        f.samples = samples;
        f.seed = seed;
        f.dt = dt;
        f.duration = duration;
        f.controller = controller;
        f.compare = std::move(compare);
        f.worst = worst;
        f.rank_by = rank_by;
        f.formats = std::move(formats);
        f.mat_version = mat_version;
        return run_batch(f, jobs, out);
      },
      py::arg("scenario") = py::none(), py::kw_only(), py::arg("spec") = py::none(),
      py::arg("vary") = std::vector<std::string>{}, py::arg("samples") = py::none(), py::arg("seed") = py::none(),
      py::arg("dt") = py::none(), py::arg("duration") = py::none(), py::arg("controller") = py::none(),
      py::arg("compare") = std::vector<std::string>{}, py::arg("worst") = py::none(), py::arg("rank_by") = py::none(),
      py::arg("formats") = std::vector<std::string>{}, py::arg("mat_version") = py::none(), py::arg("jobs") = py::none(),
      py::arg("out") = py::none(),
      "`hstsim batch`: a campaign over `scenario` with vary=['PATH=DIST', ...], or over the campaign "
      "file spec=..., the other options as the command's flags (controller 'plugin:FILE.so', "
      "compare=['adaptive', 'plugin:FILE.so']). Writes the campaign directory `out` (as --out; "
      "without it a temporary one, removed) with every file but the plots; a BatchResult.");
}

}  // namespace hstsim::python
