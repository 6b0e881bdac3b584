// Campaign throughput (tests/bench/RESULTS.md): 1,000 samples of a 100 s paper-case2 scenario
// (fault start, motor and stuck force drawn) three ways:
//   sum_of_single_runs   each sample's scenario run alone by runtime::run_headless, one after
//                        the other, only the runs timed: what the samples cost in themselves
//   campaign/jobs:1, :2  the whole `hstsim batch` (study::start_campaign: draws, validation,
//                        the rows on disk, summary, worst files, plots), 1 and 2 worker threads
// and, at the end, the two ratios RESULTS.md records: jobs:1 over jobs:2 (the speed-up on 2 cores)
// and jobs:2 over (sum of single runs / 2 cores) (the overhead of the campaign machinery).
// HSTSIM_BENCH_SAMPLES changes the number of samples.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <unistd.h>

#include "engine/runtime/headless_run.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/render/renderer.hpp"
#include "server/study/campaign_directory.hpp"
#include "server/study/campaign_plots.hpp"

namespace {

using namespace hstsim;
namespace fs = std::filesystem;

std::map<std::string, double> g_seconds;  // benchmark -> wall seconds of its one iteration

std::uint64_t samples() {
  const char* n = std::getenv("HSTSIM_BENCH_SAMPLES");
  return n ? std::strtoull(n, nullptr, 10) : 1000;
}

study::CampaignSpec spec() {
  study::CampaignSpec s;
  s.scenario = study::base_scenario_json("paper-case2");
  s.scenario_source = "paper-case2";
  s.duration = 100.0;
  s.samples = samples();
  s.seed = 1;
  for (const char* v : {"faults[0].from=uniform(20,95)", "faults[0].motor,faults[1].motor,faults[2].motor=int(1,16)",
                        "faults[0].force[0].const=uniform(0,4e5)"})
    s.vary.push_back(study::parse_vary_argument(v));
  return s;
}

void BM_SumOfSingleRuns(benchmark::State& state) {
  const study::Campaign c(spec());
  double total = 0;
  for (auto _ : state) {
    total = 0;
    for (std::uint64_t i = 0; i < c.total(); ++i) {
      const Scenario sc = codec::scenario_from_json(c.scenario_json(c.draws(i)));
      const auto t0 = std::chrono::steady_clock::now();
      const runtime::HeadlessRun run = runtime::run_headless(sc, [](const Simulation&) {});
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      benchmark::DoNotOptimize(run.metrics.max_abs_e);
    }
    state.SetIterationTime(total);
  }
  g_seconds["single"] = total;
  state.counters["samples"] = static_cast<double>(c.total());
  state.counters["ms_per_sample"] = 1e3 * total / static_cast<double>(c.total());
}
BENCHMARK(BM_SumOfSingleRuns)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

void BM_Campaign(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  static std::unique_ptr<render::Renderer> renderer = render::make_renderer();
  const fs::path dir = fs::temp_directory_path() / ("hstsim_campaign_bench_" + std::to_string(::getpid()));
  double run_s = 0, total = 0;
  for (auto _ : state) {
    fs::remove_all(dir);
    study::BatchOptions o;
    o.jobs = jobs;
    o.plots.draw = study::campaign_plotter([] { return renderer.get(); });
    const auto t0 = std::chrono::steady_clock::now();
    const study::BatchResult r = study::start_campaign(spec(), {}, dir.string(), o);
    total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.finished) state.SkipWithError(("campaign did not finish: " + r.error).c_str());
    run_s = r.progress.elapsed_s;
    state.SetIterationTime(total);
  }
  fs::remove_all(dir);
  g_seconds["jobs" + std::to_string(jobs)] = total;
  g_seconds["run_jobs" + std::to_string(jobs)] = run_s;
  state.counters["run_phase_s"] = run_s;
  state.counters["finish_s"] = total - run_s;
}
BENCHMARK(BM_Campaign)->Arg(1)->Arg(2)->ArgName("jobs")->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (g_seconds.count("single") && g_seconds.count("jobs1") && g_seconds.count("jobs2")) {
    const double cores = 2.0;
    std::printf("speed-up, jobs 1 over jobs 2:                       %.2fx (the issue asks >= 1.8x)\n",
                g_seconds["jobs1"] / g_seconds["jobs2"]);
    std::printf("campaign (jobs 2) over the single runs / %.0f cores: %.3f (the issue asks <= 1.15); run phase alone %.3f\n",
                cores, g_seconds["jobs2"] / (g_seconds["single"] / cores), g_seconds["run_jobs2"] / (g_seconds["single"] / cores));
  }
  return 0;
}
