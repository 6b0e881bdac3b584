#include "engine/runtime/headless_run.hpp"

#include <optional>

#include "engine/core/lyapunov_monitor.hpp"

namespace hstsim::runtime {

namespace {

bool at_visit(const Simulation& sim, const HeadlessOptions& o) {
  if (o.every_steps == 0) return sim.at_output();
  return sim.at_grid() && static_cast<std::uint64_t>(sim.grid_index()) % o.every_steps == 0;
}

}  // namespace

HeadlessRun run_headless(const Scenario& scenario, const OutputVisitor& on_output, const HeadlessOptions& options) {
  Simulation sim(scenario);
  MetricsAccumulator metrics;
  HeadlessRun run;
  auto collect_refused = [&] {
    for (SimEvent& e : sim.take_events())
      if (e.kind == SimEvent::Kind::command_error) run.refused.push_back(std::move(e));
  };
  metrics.add(sim, 0.0);
  if (at_visit(sim, options)) on_output(sim);
  while (!sim.done() && sim.time() < options.until) {
    sim.step();
    metrics.add(sim, sim.last_step());
    if (at_visit(sim, options)) {
      on_output(sim);
      collect_refused();
    }
  }
  collect_refused();
  run.metrics = metrics.result();
  run.status = sim.status();
  run.end_time = sim.time();
  return run;
}

HeadlessRun run_headless_rows(const Scenario& scenario, const RowVisitor& on_row, const HeadlessOptions& options) {
  LightSample row;  // reused: light_sample() does not allocate
  std::optional<LyapunovMonitor> monitor;  // the V2 column, of the simulation run_headless owns
  return run_headless(
      scenario,
      [&](const Simulation& sim) {
        if (!monitor) monitor.emplace(sim);
        sim.light_sample(row);
        monitor->annotate(row);
        on_row(row, sim);
      },
      options);
}

}  // namespace hstsim::runtime
