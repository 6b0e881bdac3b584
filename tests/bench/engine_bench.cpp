// Engine throughput: integrator steps per second on the presets (no trace, no I/O), and the
// same scenario through the naive reference integrator for the ratio in the README.

#include <benchmark/benchmark.h>

#include "engine/core/simulation.hpp"
#include "naive_reference.hpp"
#include "server/codec/preset_library.hpp"

namespace {

using namespace hstsim;

void BM_EnginePreset(benchmark::State& state, const char* preset) {
  const Scenario sc = codec::load_scenario(preset);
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
BENCHMARK_CAPTURE(BM_EnginePreset, paper_case2, "paper-case2")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_EnginePreset, paper_case1, "paper-case1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EnginePreset, paper_case3, "paper-case3")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EnginePreset, paper_case4, "paper-case4")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EnginePreset, paper_case5, "paper-case5")->Unit(benchmark::kMillisecond);

// One step at a time, to separate the step's own cost from the run's set-up.
void BM_EngineStep(benchmark::State& state) {
  Scenario sc = codec::load_scenario("paper-case2");
  sc.duration = 1e9;
  Simulation sim(sc);
  for (auto _ : state) sim.step();
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EngineStep);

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
