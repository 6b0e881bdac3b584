// Engine throughput: integrator steps per second on the presets (no trace, no I/O), and the
// same scenario through the naive reference integrator for the ratio (tests/bench/RESULTS.md).

#include <benchmark/benchmark.h>

#include <cmath>

#include "bench_line.hpp"
#include "engine/core/line.hpp"
#include "engine/core/lyapunov_monitor.hpp"
#include "engine/core/simulation.hpp"
#include "engine/plugin/plugin_library.hpp"
#include "engine/runtime/history_store.hpp"
#include "naive_reference.hpp"
#include "server/codec/scenario_request.hpp"

namespace {

using namespace hstsim;

// Whole runs of `sc`, with steps/s and simulated seconds per second (per CPU second, as every
// rate of Google Benchmark).
void run_whole(benchmark::State& state, const Scenario& sc) {
  std::uint64_t steps = 0;
  for (auto _ : state) {
    Simulation sim(sc);
    while (!sim.done()) sim.step();
    steps += sim.steps();
    benchmark::DoNotOptimize(sim.point());
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["realtime_x"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * sc.duration, benchmark::Counter::kIsRate);
}

void BM_EnginePreset(benchmark::State& state, const char* preset) { run_whole(state, codec::load_scenario(preset)); }
BENCHMARK_CAPTURE(BM_EnginePreset, paper_case2, "paper-case2")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_EnginePreset, paper_case1, "paper-case1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EnginePreset, paper_case3, "paper-case3")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EnginePreset, paper_case4, "paper-case4")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EnginePreset, paper_case5, "paper-case5")->Unit(benchmark::kMillisecond);

// The pid example plugin (assets/controllers/pid.c, same bits as the built-in) against the
// built-in pid on paper-case2: the cost of calling a law through the C ABI in every RK4 stage.
Scenario with_pid(bool plugin) {
  Scenario sc = codec::load_scenario("paper-case2");
  sc.controller.kind = plugin ? ControllerKind::plugin : ControllerKind::pid;
  if (plugin) {
    sc.controller.plugin.library = PID_PLUGIN;
    sc.controller.plugin.law = load_plugin_library(PID_PLUGIN);
  }
  return sc;
}
void BM_PidBuiltin(benchmark::State& state) { run_whole(state, with_pid(false)); }
void BM_PidPlugin(benchmark::State& state) { run_whole(state, with_pid(true)); }
BENCHMARK(BM_PidBuiltin)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_PidPlugin)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// A 100 km line (bench_line.hpp): 14 modes by position, each crossing located inside its step,
// ramps by position evaluated at every RK4 stage, the reference the line makes (about 60
// transitions), paper-case2's controller and motor failures. About 25 simulated minutes at
// dt = 1 ms; the issue asks for at least 5,000x real time.
void BM_Line100km(benchmark::State& state) {
  Scenario sc = codec::load_scenario("paper-case2");
  sc.name = "bench-100km";
  sc.line = bench::line_100km();
  apply_line(sc, false);
  run_whole(state, sc);
  state.counters["sim_s"] = sc.duration;
  state.counters["modes"] = static_cast<double>(sc.modes.size());
  state.counters["transitions"] = static_cast<double>(sc.reference.transitions.size());
}
BENCHMARK(BM_Line100km)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// One step at a time, to separate the step's own cost from the run's set-up.
void BM_EngineStep(benchmark::State& state) {
  Scenario sc = codec::load_scenario("paper-case2");
  sc.duration = 1e9;
  Simulation sim(sc);
  for (auto _ : state) sim.step();
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EngineStep);

// One step late in a long run (t >= 30,000 s, where `hstsim serve` at max speed is within a
// minute): t = k dt then varies h in more of its last bits than 1e-9 dt, and the sine bank
// recomputed its rotation (four sin/cos per disturbance term) nearly every step, 1.6x the
// step's cost; it now treats h within rounding of t as the nominal step. Its steps/s should
// match BM_EngineStep's.
void BM_EngineStepLateInALongRun(benchmark::State& state) {
  Scenario sc = codec::load_scenario("paper-case2");
  sc.duration = 1e9;
  Simulation sim(sc);
  while (sim.time() < 30000.0) sim.step();
  for (auto _ : state) sim.step();
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EngineStepLateInALongRun);

// What `hstsim serve` adds to the engine at max speed: every 10 ms of simulated time a light
// sample, V2 from the Lyapunov monitor (computed only now, not in every step) and the append to
// the live history, as SimRunner::record does. Its steps/s over BM_EnginePreset/paper_case2's is
// the share of the engine's speed that the history leaves (tests/bench/RESULTS.md); v2:0 is
// the same without V2, to show what the monitor's share of that cost is.
void BM_EngineWithHistory(benchmark::State& state) {
  const Scenario sc = codec::load_scenario("paper-case2");
  std::uint64_t steps = 0;
  // One store for all iterations, cleared per run as SimRunner's is on each load: its 10-minute
  // ring is allocated (and its pages touched) once per server, not once per run.
  runtime::HistoryStore history;
  for (auto _ : state) {
    Simulation sim(sc);
    LyapunovMonitor monitor(sim);
    history.clear();
    LightSample sample;
    double next = 0.0;
    while (!sim.done()) {
      sim.step();
      if (sim.time() >= next - 1e-11) {
        sim.light_sample(sample);
        if (state.range(0) != 0) monitor.annotate(sample);
        history.append(sample);
        next = (std::floor(sim.time() / 0.01 + 1e-6) + 1.0) * 0.01;
      }
    }
    steps += sim.steps();
    benchmark::DoNotOptimize(history.size());
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EngineWithHistory)->ArgName("v2")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_NaiveReference(benchmark::State& state) {
  const Scenario sc = codec::load_scenario("paper-case2");
  std::uint64_t steps = 0;
  for (auto _ : state) {
    const bench::NaiveResult r = bench::naive_run(sc);
    steps += r.steps;
    benchmark::DoNotOptimize(r.final_e);
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NaiveReference)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
