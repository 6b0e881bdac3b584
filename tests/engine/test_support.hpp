#pragma once
// Helpers shared by the engine tests: run a scenario and collect what a test needs.

#include <functional>
#include <vector>

#include "engine/core/lyapunov_monitor.hpp"
#include "engine/core/run_metrics.hpp"
#include "engine/core/simulation.hpp"

namespace hstsim::fixtures {

/// The sample at the simulation's point with the monitor's fields (V2, the true xi) filled in.
inline Sample observed(const Simulation& sim, LyapunovMonitor& monitor) {
  Sample s = sim.sample();
  monitor.annotate(s);
  return s;
}

struct RunResult {
  std::vector<Sample> samples;  // at every output time, with V2 and the true xi
  RunMetrics metrics;
  SimStatus status;
};

/// Runs to the end; `on_step` (optional) sees the simulation after every step.
inline RunResult run(const Scenario& sc, const std::function<void(const Simulation&)>& on_step = {}) {
  RunResult r;
  Simulation sim(sc);
  LyapunovMonitor monitor(sim);
  MetricsAccumulator acc;
  acc.add(sim, 0.0);
  if (sim.at_output()) r.samples.push_back(observed(sim, monitor));
  while (!sim.done()) {
    sim.step();
    acc.add(sim, sim.last_step());
    if (on_step) on_step(sim);
    if (sim.at_output()) r.samples.push_back(observed(sim, monitor));
  }
  r.metrics = acc.result();
  r.status = sim.status();
  return r;
}

/// The known switching instants of the paper scenarios (modes, ramp end, failure pieces).
inline const std::vector<double>& paper_switches() {
  static const std::vector<double> s = {400, 600, 800, 804, 1000, 1200, 1400};
  return s;
}

inline bool spans_switch(double t0, double t1, const std::vector<double>& switches) {
  for (double s : switches)
    if (t0 < s + 1e-9 && t1 > s - 1e-9) return true;
  return false;
}

}  // namespace hstsim::fixtures
