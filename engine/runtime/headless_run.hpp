#pragma once
// A scenario run headless, as fast as it goes: what `hstsim run` does, as a library. No clock, no
// thread, no I/O: every step point feeds the metrics, every output time (the scenario's grid
// j * output_every, the initial point included) goes to the caller, and the scheduled commands the
// run refuses when their time comes are collected. The caller writes the files.

#include <functional>
#include <vector>

#include "engine/core/run_metrics.hpp"
#include "engine/core/simulation.hpp"

namespace hstsim::runtime {

struct HeadlessRun {
  RunMetrics metrics;           // over every step point, not the trace
  SimStatus status;             // finished, or diverged with its time and reason
  double end_time = 0.0;        // s, where the run stopped
  /// Scheduled commands the run refused when their time came (validation cannot see the run's
  /// state then: a repair of a fault that has already ended, an injection on a motor already
  /// failed): the command_error events, in the order they happened.
  std::vector<SimEvent> refused;
};

/// Called at every output time, with the simulation standing on it; read it, do not step it.
using OutputVisitor = std::function<void(const Simulation&)>;

/// Runs `scenario` (valid: see validate()) to its end or its divergence. Exceptions thrown by
/// `on_output` end the run and propagate.
HeadlessRun run_headless(const Scenario& scenario, const OutputVisitor& on_output);

}  // namespace hstsim::runtime
