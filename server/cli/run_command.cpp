// hstsim run: the scenario as fast as it goes, a trace and the metrics. The run is
// runtime::run_headless, the files' formats are the codec's; this file wires them to the command
// line, the output directory and the terminal.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "engine/core/lyapunov_monitor.hpp"
#include "engine/runtime/headless_run.hpp"
#include "server/cli/cli_options.hpp"
#include "server/cli/progress_bar.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/run_overrides.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/codec/trace_csv.hpp"

namespace hstsim::cli {

namespace {

/// The scenario with the command-line overrides, re-validated so that a bad --dt is named as such.
Scenario prepare(const RunOptions& o) {
  Scenario sc = codec::load_scenario(o.scenario);
  codec::apply_run_overrides(sc, {o.dt, o.duration, o.output_every, o.controller});
  return sc;
}

std::string time_text(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "t = %.1f s", t);
  return buf;
}

}  // namespace

int run_command(const RunOptions& o) {
  Scenario sc;
  try {
    sc = prepare(o);
  } catch (const codec::CodecError& e) {
    // Every mistake, one line each, naming its field.
    for (const Error& err : e.errors()) std::fprintf(stderr, "hstsim run: %s\n", to_string(err).c_str());
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "hstsim run: --out: cannot create %s: %s\n", o.out_dir.c_str(), ec.message().c_str());
    return 2;
  }
  const std::filesystem::path dir(o.out_dir);

  const auto t0 = std::chrono::steady_clock::now();
  ProgressBar bar(o.progress);
  runtime::HeadlessRun run;
  try {
    codec::TraceCsvFile trace((dir / "trace.csv").string(), xi_size(sc.controller));
    LightSample row;  // reused: light_sample() does not allocate
    std::optional<LyapunovMonitor> monitor;  // the V2 column
    run = runtime::run_headless(sc, [&](const Simulation& sim) {
      if (!monitor) monitor.emplace(sim);
      sim.light_sample(row);
      monitor->annotate(row);
      trace.write(row);
      if (bar.due()) bar.update(sim.time() / sc.duration, time_text(sim.time()));
    });
    trace.close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hstsim run: --out: %s\n", e.what());
    return 2;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.done(run.end_time / sc.duration, time_text(run.end_time));
  for (const SimEvent& e : run.refused)
    std::fprintf(stderr, "hstsim run: warning: at t = %.6g s, %s\n", e.t, e.text.c_str());

  std::ofstream out(dir / "metrics.json");
  out << codec::run_report_to_json(sc, run, wall).dump(2) << "\n";
  if (!out) {
    std::fprintf(stderr, "hstsim run: --out: cannot write metrics.json\n");
    return 2;
  }
  if (run.status.state == RunState::diverged) {
    std::fprintf(stderr, "hstsim run: %s diverged at t = %.6g s: %s\n", sc.name.c_str(), run.status.t,
                 run.status.reason.c_str());
    return 1;
  }
  return 0;
}

}  // namespace hstsim::cli
