// Snapshot rendering: a 1280x720 PNG of a full 2000 s run at 1 kHz (paper-case2 recorded at
// every step: 2,000,001 samples per series), render plus PNG encode, with the renderer created
// once as the server and `hstsim snapshot` use it. The pieces (decimation, encoding) alone too.
//
//   render_bench [--dump-dir=DIR] [Google Benchmark flags]
// --dump-dir writes the plotted columns as raw little-endian float64 files (t, x, xm, e) for
// matplotlib_render.py, so that both draw exactly the same data (render_compare.sh).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "engine/core/simulation.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/render/column_decimation.hpp"
#include "server/render/png_encoder.hpp"
#include "server/render/renderer.hpp"
#include "server/render/track_figure.hpp"

namespace {

using namespace hstsim;

const render::SessionTrack& full_run() {
  static const render::SessionTrack session = [] {
    const Scenario sc = codec::load_scenario("paper-case2");
    Simulation sim(sc);
    render::SessionTrack s;
    render::RunTrack& c = s.runs.emplace_back();
    const render::TrackColumnSet all{true, true, true, true, true, true, true};
    c.reserve(static_cast<std::size_t>(sc.duration / sc.dt) + 16, all);
    auto keep = [&] {
      const Sample p = sim.sample();
      c.append(sim.point(), all, p.healthy_true, p.healthy_est);
    };
    keep();
    while (!sim.done()) {
      sim.step();
      keep();
    }
    s.intervals = render::scenario_intervals(sim.scenario(), sim.faults(), sc.duration);
    s.title = sc.name;
    return s;
  }();
  return session;
}

/// The run the session holds.
const render::RunTrack& full_track() { return full_run().runs.front(); }

render::Renderer& renderer() {
  static const std::unique_ptr<render::Renderer> r = render::make_renderer();
  return *r;
}

void BM_RenderFullRun(benchmark::State& state, const char* panels, render::Theme theme) {
  const render::RunTrack& c = full_track();
  const render::Figure fig = render::build_track_figure(full_run(), render::parse_track_panels(panels), 0.0, c.t.back());
  render::RenderOptions opt;
  opt.theme = theme;
  std::size_t bytes = 0;
  renderer().render_png(fig, opt);  // the first frame compiles llvmpipe's shader variants
  for (auto _ : state) {
    const std::vector<std::uint8_t> png = renderer().render_png(fig, opt);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  std::size_t series = 0;
  for (const render::Panel& p : fig.panels) series += p.series.size();
  state.counters["samples_per_series"] = static_cast<double>(c.size());
  state.counters["series"] = static_cast<double>(series);
  state.counters["png_kB"] = static_cast<double>(bytes) / 1e3;
  state.SetLabel(renderer().backend());
}
BENCHMARK_CAPTURE(BM_RenderFullRun, distance_error, "distance,error", render::Theme::light)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_RenderFullRun, all_panels, "distance,error,speed_error,force,healthy", render::Theme::light)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFullRun, distance_error_print, "distance,error", render::Theme::print)
    ->Unit(benchmark::kMillisecond);

// Building the figure copies the columns (what a snapshot pays once per image).
void BM_BuildTrackFigure(benchmark::State& state) {
  const render::RunTrack& c = full_track();
  const auto panels = render::parse_track_panels("distance,error");
  for (auto _ : state) {
    render::Figure f = render::build_track_figure(full_run(), panels, 0.0, c.t.back());
    benchmark::DoNotOptimize(f.panels.data());
  }
}
BENCHMARK(BM_BuildTrackFigure)->Unit(benchmark::kMillisecond);

void BM_DecimateOneSeries(benchmark::State& state) {
  const render::RunTrack& c = full_track();
  std::vector<std::size_t> kept;
  for (auto _ : state) {
    render::decimate_min_max(c.t, c.e, 0.0, c.t.back(), 1200, kept);
    benchmark::DoNotOptimize(kept.data());
  }
  state.counters["kept"] = static_cast<double>(kept.size());
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(c.size()) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DecimateOneSeries)->Unit(benchmark::kMillisecond);

void BM_EncodePng1280x720(benchmark::State& state) {
  // A frame of the real figure, decoded from nothing: draw once, keep the RGBA the encoder sees.
  std::vector<std::uint8_t> rgba(1280 * 720 * 4, 255);
  for (int y = 0; y < 720; ++y)
    for (int x = 0; x < 1280; ++x)
      if ((x % 97 == 0) || (y % 61 == 0) || std::abs(y - 360 - static_cast<int>(200 * std::sin(x * 0.01))) < 2)
        std::memset(&rgba[(static_cast<std::size_t>(y) * 1280 + x) * 4], 40, 3);
  for (auto _ : state) {
    const auto png = render::encode_png_rgb(rgba.data(), 1280, 720, true);
    benchmark::DoNotOptimize(png.data());
  }
}
BENCHMARK(BM_EncodePng1280x720)->Unit(benchmark::kMillisecond);

bool dump(const std::string& dir) {
  const render::RunTrack& c = full_track();
  const std::pair<const char*, const std::vector<double>*> cols[] = {{"t", &c.t}, {"x", &c.x}, {"xm", &c.xm}, {"e", &c.e}};
  for (const auto& [name, col] : cols) {
    const std::string path = dir + "/" + name + ".f64";
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || std::fwrite(col->data(), sizeof(double), col->size(), f) != col->size()) {
      std::fprintf(stderr, "render_bench: cannot write %s\n", path.c_str());
      if (f) std::fclose(f);
      return false;
    }
    std::fclose(f);
  }
  // The intervals, one per line: kind t0 t1 label.
  const std::string path = dir + "/intervals.txt";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  for (const render::Interval& iv : full_run().intervals)
    std::fprintf(f, "%s %.17g %.17g %s\n", iv.kind == render::Interval::Kind::mode ? "mode" : "fault", iv.t0, iv.t1,
                 iv.label.c_str());
  std::fclose(f);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    constexpr const char* flag = "--dump-dir=";
    if (std::strncmp(argv[i], flag, std::strlen(flag)) == 0) {
      if (!dump(argv[i] + std::strlen(flag))) return 1;
      continue;
    }
    rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  if (benchmark::ReportUnrecognizedArguments(n, rest.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
