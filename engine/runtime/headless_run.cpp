#include "engine/runtime/headless_run.hpp"

namespace hstsim::runtime {

HeadlessRun run_headless(const Scenario& scenario, const OutputVisitor& on_output) {
  Simulation sim(scenario);
  MetricsAccumulator metrics;
  HeadlessRun run;
  auto collect_refused = [&] {
    for (SimEvent& e : sim.take_events())
      if (e.kind == SimEvent::Kind::command_error) run.refused.push_back(std::move(e));
  };
  metrics.add(sim.point(), 0.0);
  if (sim.at_output()) on_output(sim);
  while (!sim.done()) {
    sim.step();
    metrics.add(sim.point(), sim.last_step());
    if (sim.at_output()) {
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

}  // namespace hstsim::runtime
