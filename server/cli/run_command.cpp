// hstsim run: the scenario as fast as it goes, a trace and the metrics; with a comparison
// ("compare" in the file, or --compare), one run per controller, each written under its name.
// The run is runtime::run_headless, the files' formats are the codec's; this file wires them to
// the command line, the output directory and the terminal.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "engine/runtime/headless_run.hpp"
#include "server/cli/cli_options.hpp"
#include "server/cli/progress_bar.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/run_status.hpp"
#include "engine/plugin/plugin_library.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/codec/trace_csv.hpp"
#include "server/codec/trace_mat.hpp"
#include "server/module/module_loader.hpp"
#include "hstsim_version.hpp"

namespace hstsim::cli {

namespace {

namespace fs = std::filesystem;

/// What to run: one unnamed scenario, or the named runs of a comparison, with the command-line
/// overrides. The file is read once.
std::vector<codec::ComparedRun> prepare(const RunOptions& o, bool& comparison) {
  codec::ScenarioRequest request;
  // --line alone: the line with the default scenario (the paper's train and adaptive law).
  if (!o.scenario.empty()) request.source = o.scenario;
  request.line_file = o.line;
  request.compare = o.compare;
  request.overrides = {o.dt, o.duration, o.output_every, o.controller};
  request.plugins = load_plugin_library;
  codec::LoadedScenario loaded = codec::load_scenario_request(request);
  comparison = !loaded.compare.empty();
  return codec::runs_of(std::move(loaded));
}

std::string time_text(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "t = %.1f s", t);
  return buf;
}

/// The file of a run: trace.csv alone, trace-<name>.csv in a comparison.
fs::path named(const fs::path& dir, const std::string& stem, const std::string& name, const char* ext) {
  return dir / (name.empty() ? stem + ext : stem + "-" + name + ext);
}

bool wants(const RunOptions& o, const char* format) { return std::find(o.formats.begin(), o.formats.end(), format) != o.formats.end(); }

/// One run into its trace files (trace.csv and/or trace.mat); throws on a write failure.
runtime::HeadlessRun run_one(const RunOptions& o, const Scenario& sc, const fs::path& dir, const std::string& name,
                             ProgressBar& bar, std::size_t index, std::size_t count) {
  const TraceShape shape = trace_shape(sc.controller);
  std::optional<codec::TraceCsvFile> csv;
  if (wants(o, "csv")) csv.emplace(named(dir, "trace", name, ".csv").string(), shape);
  std::optional<codec::TraceTable> table;
  if (wants(o, "mat")) table.emplace(shape);
  runtime::HeadlessRun run = runtime::run_headless_rows(
      sc,
      [&](const LightSample& row, const Simulation& sim) {
        if (csv) csv->write(row);
        if (table) table->append(row);
        if (bar.due())
          bar.update((static_cast<double>(index) + sim.time() / sc.duration) / static_cast<double>(count),
                     time_text(sim.time()));
      },
      {o.every_steps});
  if (csv) csv->close();
  if (table) {
    const codec::TraceMatInfo info{sc.name, sc.dt, codec::trace_spacing_text(sc, o.every_steps), "hstsim run", kVersion};
    codec::write_trace_mat(named(dir, "trace", name, ".mat").string(), *table, info,
                           codec::parse_mat_version(o.mat_version, "--mat-version"));
  }
  return run;
}

/// The comparison's table on the terminal, in the order of the list.
void print_table(const std::vector<codec::ComparedRun>& runs, const std::vector<runtime::HeadlessRun>& results) {
  std::printf("%-20s %-9s %12s %12s %10s %10s %10s\n", "controller", "status", "max|e|>100s", "final |e|", "RMS e",
              "max |F|", "chatter");
  std::printf("%-20s %-9s %12s %12s %10s %10s %10s\n", "", "", "[mm]", "[mm]", "[mm]", "[kN]", "[Hz]");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunMetrics& m = results[i].metrics;
    std::printf("%-20s %-9s %12.3f %12.4f %10.3f %10.1f %10.2f\n", runs[i].name.c_str(),
                codec::run_status_name(results[i].status.state), 1e3 * m.max_abs_e_after_100s, 1e3 * m.final_abs_e,
                1e3 * m.rms_e, 1e-3 * m.max_abs_F, m.chattering_hz);
  }
}

/// What a railway engineer reads besides the tracking: energy, comfort, and the stops when the
/// scenario has a line (engine/MODEL.md, "Energy, comfort and stops").
void print_ride_table(const std::vector<codec::ComparedRun>& runs, const std::vector<runtime::HeadlessRun>& results) {
  bool stops = false;
  for (const codec::ComparedRun& r : runs) stops = stops || r.scenario.line.has_value();
  std::printf("\n%-20s %10s %10s %10s %10s %10s %10s %10s", "controller", "drawn", "returned", "net", "net/km",
              "max|jerk|", "RMS jerk", ">comfort");
  if (stops) std::printf(" %10s %10s", "max delay", "max stop");
  std::printf("\n%-20s %10s %10s %10s %10s %10s %10s %10s", "", "[kWh]", "[kWh]", "[kWh]", "[kWh/km]", "[m/s^3]",
              "[m/s^3]", "[s]");
  if (stops) std::printf(" %10s %10s", "[s]", "[m]");
  std::printf("\n");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunMetrics& m = results[i].metrics;
    std::printf("%-20s %10.2f %10.2f %10.2f %10.3f %10.3f %10.3f %10.1f", runs[i].name.c_str(), m.energy_drawn_kwh,
                m.energy_returned_kwh, m.energy_net_kwh, m.energy_net_kwh_per_km, m.max_abs_jerk, m.rms_jerk,
                m.jerk_above_comfort_s);
    if (stops) std::printf(" %10.2f %10.3f", m.worst_delay_s, m.worst_stop_error_m);
    std::printf("\n");
  }
}

}  // namespace

int run_command(const RunOptions& o) {
  std::vector<codec::ComparedRun> runs;
  bool comparison = false;
  try {
    runs = prepare(o, comparison);
  } catch (const Refusal& e) {
    // Every mistake, one line each, naming its field.
    for (const Error& err : e.errors()) std::fprintf(stderr, "hstsim run: %s\n", to_string(err).c_str());
    return 2;
  }
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "hstsim run: --out: cannot create %s: %s\n", o.out_dir.c_str(), ec.message().c_str());
    return 2;
  }
  const fs::path dir(o.out_dir);

  ProgressBar bar(o.progress);
  std::vector<runtime::HeadlessRun> results;
  nlohmann::json metrics = nlohmann::json::object();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Scenario& sc = runs[i].scenario;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      results.push_back(run_one(o, sc, dir, runs[i].name, bar, i, runs.size()));
    } catch (const module::MissingModule& e) {  // --format mat without the MAT module: not --out's fault
      std::fprintf(stderr, "hstsim run: %s\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hstsim run: --out: %s\n", e.what());
      return 2;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const runtime::HeadlessRun& run = results.back();
    for (const runtime::RunnerEvent& e : run.refused)
      std::fprintf(stderr, "hstsim run: warning: %s%sat t = %.6g s, %s\n", runs[i].name.c_str(),
                   runs[i].name.empty() ? "" : ": ", e.t, e.text.c_str());
    nlohmann::json report = codec::run_report_to_json(sc, run, wall);
    if (comparison) metrics[runs[i].name] = std::move(report);
    else metrics = std::move(report);
  }
  const runtime::HeadlessRun& last = results.back();
  bar.done((static_cast<double>(runs.size() - 1) + last.end_time / runs.back().scenario.duration) / static_cast<double>(runs.size()),
           time_text(last.end_time));

  std::ofstream out(dir / "metrics.json");
  out << metrics.dump(2) << "\n";
  if (!out) {
    std::fprintf(stderr, "hstsim run: --out: cannot write metrics.json\n");
    return 2;
  }
  if (comparison) {
    print_table(runs, results);
    print_ride_table(runs, results);
  }
  int status = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (results[i].status.state != RunState::diverged) continue;
    std::fprintf(stderr, "hstsim run: %s%s%s diverged at t = %.6g s: %s\n", runs[i].scenario.name.c_str(),
                 runs[i].name.empty() ? "" : ", ", runs[i].name.c_str(), results[i].status.t, results[i].status.reason.c_str());
    status = 1;
  }
  return status;
}

}  // namespace hstsim::cli
