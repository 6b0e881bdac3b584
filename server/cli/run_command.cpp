// hstsim run: the scenario as fast as it goes, a trace and the metrics.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "engine/core/run_metrics.hpp"
#include "engine/core/simulation.hpp"
#include "server/cli/cli_options.hpp"
#include "server/cli/trace_writer.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::cli {

namespace {

/// Applies the command-line overrides and re-validates, so that a bad --dt is named as such.
Scenario prepare(const RunOptions& o) {
  Scenario sc = codec::load_scenario(o.scenario);
  if (o.dt) sc.dt = *o.dt;
  if (o.duration) sc.duration = *o.duration;
  if (o.output_every) sc.output_every = *o.output_every;
  if (o.controller) {
    if (*o.controller == "adaptive") sc.controller.kind = ControllerKind::adaptive;
    if (*o.controller == "fixed_gain") sc.controller.kind = ControllerKind::fixed_gain;
    if (*o.controller == "pid") sc.controller.kind = ControllerKind::pid;
  }
  const auto errors = validate(sc);
  if (!errors.empty()) {
    std::string field = errors.front().path;
    if (field == "dt" && o.dt) field = "--dt";
    if (field == "duration" && o.duration) field = "--duration";
    if (field == "output_every" && o.output_every) field = "--output-every";
    throw codec::CodecError(field, errors.front().message);
  }
  return sc;
}

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}
  void update(double t, double total) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    draw(t, total);
  }
  void done(double t, double total) {
    if (!enabled_) return;
    draw(t, total);
    std::fputc('\n', stderr);
  }

 private:
  void draw(double t, double total) {
    const int width = 40;
    const double frac = total > 0 ? std::min(1.0, t / total) : 1.0;
    const int fill = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r[%.*s%*s] %3.0f%%  t = %.1f s", fill, "########################################",
                 width - fill, "", frac * 100.0, t);
    std::fflush(stderr);
  }
  bool enabled_;
  std::chrono::steady_clock::time_point last_{};
};

const char* state_name(RunState s) {
  switch (s) {
    case RunState::running: return "running";
    case RunState::finished: return "finished";
    case RunState::diverged: return "diverged";
  }
  return "?";
}

}  // namespace

int run_command(const RunOptions& o) {
  Scenario sc;
  try {
    sc = prepare(o);
  } catch (const codec::CodecError& e) {
    std::fprintf(stderr, "hstsim run: %s%s%s\n", e.path().c_str(), e.path().empty() ? "" : ": ", e.what());
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "hstsim run: --out: cannot create %s: %s\n", o.out_dir.c_str(), ec.message().c_str());
    return 2;
  }
  const int n_xi = sc.controller.failure_compensation ? static_cast<int>(sc.controller.basis.size()) + 1 : 0;
  const std::filesystem::path dir(o.out_dir);

  const auto t0 = std::chrono::steady_clock::now();
  Simulation sim(sc);
  MetricsAccumulator metrics;
  ProgressBar bar(o.progress);
  // Scheduled commands the run refused when their time came (validation cannot see the run's
  // state: a repair of a fault that has already ended, an injection on a motor already failed).
  std::vector<SimEvent> refused;
  auto collect_refused = [&] {
    for (SimEvent& e : sim.take_events())
      if (e.kind == SimEvent::Kind::command_error) refused.push_back(std::move(e));
  };
  try {
    TraceWriter trace((dir / "trace.csv").string(), sc.train.motors, n_xi);
    metrics.add(sim.point(), 0.0);
    if (sim.at_output()) trace.write(sim.sample());
    while (!sim.done()) {
      sim.step();
      metrics.add(sim.point(), sim.last_step());
      if (sim.at_output()) {
        trace.write(sim.sample());
        bar.update(sim.time(), sc.duration);
        collect_refused();
      }
    }
    collect_refused();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hstsim run: --out: %s\n", e.what());
    return 2;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.done(sim.time(), sc.duration);
  for (const SimEvent& e : refused)
    std::fprintf(stderr, "hstsim run: warning: at t = %.6g s, %s\n", e.t, e.text.c_str());

  const RunMetrics m = metrics.result();
  nlohmann::json j = {
      {"scenario", sc.name},
      {"controller", o.controller.value_or(sc.controller.kind == ControllerKind::adaptive     ? "adaptive"
                                           : sc.controller.kind == ControllerKind::fixed_gain ? "fixed_gain"
                                                                                               : "pid")},
      {"status", state_name(sim.status().state)},
      {"max_abs_e", m.max_abs_e},
      {"rms_e", m.rms_e},
      {"max_abs_e_after_100s", m.max_abs_e_after_100s},
      {"final_abs_e", m.final_abs_e},
      {"max_abs_ev", m.max_abs_ev},
      {"max_abs_F", m.max_abs_F},
      {"chattering_hz", m.chattering_hz},
      {"steps", m.steps},
      {"sim_time", m.sim_time},
      {"wall_s", wall},
      {"steps_per_second", wall > 0 ? m.steps / wall : 0.0},
  };
  j["refused_commands"] = nlohmann::json::array();
  for (const SimEvent& e : refused) j["refused_commands"].push_back({{"t", e.t}, {"message", e.text}});
  if (sim.status().state == RunState::diverged) {
    j["diverged_at"] = sim.status().t;
    j["reason"] = sim.status().reason;
  }
  std::ofstream out(dir / "metrics.json");
  out << j.dump(2) << "\n";
  if (!out) {
    std::fprintf(stderr, "hstsim run: --out: cannot write metrics.json\n");
    return 2;
  }
  if (sim.status().state == RunState::diverged) {
    std::fprintf(stderr, "hstsim run: %s diverged at t = %.6g s: %s\n", sc.name.c_str(), sim.status().t,
                 sim.status().reason.c_str());
    return 1;
  }
  return 0;
}

}  // namespace hstsim::cli
