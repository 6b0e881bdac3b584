#pragma once
// A scenario run headless, as fast as it goes: what `hstsim run` does, as a library, stepped as a
// live session of one run is (SessionStepper). No clock, no thread, no I/O: every step point
// feeds the metrics, every output time goes to the caller, and the scheduled commands the run
// refuses when their time comes are collected. The caller writes the files. The output times are
// the scenario's grid j * output_every (the initial point included), or every N-th point of the
// step grid k * dt: a finer or coarser trace of the same trajectory, since choosing them never
// adds a step (output_every does, where it is not a multiple of dt).

#include <cstdint>
#include <functional>
#include <vector>

#include "engine/core/constants.hpp"
#include "engine/core/run_metrics.hpp"
#include "engine/core/simulation.hpp"
#include "engine/runtime/event_log.hpp"

namespace hstsim::runtime {

struct HeadlessRun {
  RunMetrics metrics;           // over every step point, not the trace
  SimStatus status;             // finished, or diverged with its time and reason
  double end_time = 0.0;        // s, where the run stopped
  /// Scheduled commands the run refused when their time came (validation cannot see the run's
  /// state then: a repair of a fault that has already ended, an injection on a motor already
  /// failed): the command_error events, in the order they happened.
  std::vector<RunnerEvent> refused;
};

struct HeadlessOptions {
  /// 0: visit the scenario's output grid j * output_every; N >= 1: visit the step grid points
  /// k * dt with k a multiple of N instead (N = 1: every step of the grid).
  std::uint64_t every_steps = 0;
  /// s: stop at the first step point at or past this time (the run otherwise goes to its
  /// duration). The trajectory up to there is the full run's, bit for bit.
  double until = kInf;
};

/// Called at every output time, with the simulation standing on it; read it, do not step it.
using OutputVisitor = std::function<void(const Simulation&)>;
/// Called at every output time with the trace row there (LightSample with its V2 column, as the
/// server's history has it).
using RowVisitor = std::function<void(const LightSample&, const Simulation&)>;

/// Runs `scenario` (valid: see validate()) to its end, its divergence or options.until.
/// Exceptions thrown by `on_output` end the run and propagate.
HeadlessRun run_headless(const Scenario& scenario, const OutputVisitor& on_output, const HeadlessOptions& options = {});

/// The same run, handing the caller its trace rows: what `hstsim run` writes to trace.csv and
/// what the server's exports replay.
HeadlessRun run_headless_rows(const Scenario& scenario, const RowVisitor& on_row, const HeadlessOptions& options = {});

}  // namespace hstsim::runtime
