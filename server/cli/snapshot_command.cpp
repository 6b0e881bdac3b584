// hstsim snapshot: run a scenario headless, recording every step (2,000,001 samples for a
// 2000 s preset at dt = 1 ms), and render the track plot to PNG off-screen.
//
// Exit status: 2 for bad arguments or a bad scenario (one line naming the field, nothing
// written); 1 when no renderer can be created or drawing fails (nothing written), or when the
// run diverged (the plot up to the divergence is written, marked "diverged", as `hstsim run`
// writes its trace); 0 otherwise. The PNG appears atomically: written to a temporary file in the
// same directory, then renamed over --out.

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "engine/core/simulation.hpp"
#include "server/cli/cli_options.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/preset_library.hpp"
#include "server/render/renderer.hpp"
#include "server/render/track_figure.hpp"

namespace hstsim::cli {

namespace {

/// Recording costs 8 bytes per step and column (24 for distance,error; 80 for all five panels);
/// beyond this many steps in the window the command asks for a narrower one rather than
/// exhausting memory.
constexpr double kMaxRecordedSteps = 50e6;

class BadArgument : public std::runtime_error {
 public:
  BadArgument(std::string field, const std::string& message) : std::runtime_error(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

struct Request {
  Scenario scenario;
  std::vector<render::TrackPanel> panels;
  render::RenderOptions render;
  double from = 0.0, to = 0.0;  // s
};

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

/// Every check that can fail before anything runs; throws BadArgument or codec::CodecError.
Request prepare(const SnapshotOptions& o) {
  Request r;
  try {
    r.panels = render::parse_track_panels(o.panels);
  } catch (const std::invalid_argument& e) {
    throw BadArgument("--panels", e.what());
  }
  if (o.theme != "light" && o.theme != "print") throw BadArgument("--theme", "\"" + o.theme + "\" is neither light nor print");
  r.render.theme = o.theme == "print" ? render::Theme::print : render::Theme::light;
  if (o.width < 64 || o.width > 4096) throw BadArgument("--width", std::to_string(o.width) + " is outside 64..4096");
  if (o.height < 64 || o.height > 4096) throw BadArgument("--height", std::to_string(o.height) + " is outside 64..4096");
  r.render.width = o.width;
  r.render.height = o.height;

  const std::filesystem::path out(o.out);
  if (o.out.empty()) throw BadArgument("--out", "no file name");
  std::error_code ec;
  if (std::filesystem::is_directory(out, ec)) throw BadArgument("--out", o.out + " is a directory");
  const std::filesystem::path dir = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir, ec)) throw BadArgument("--out", "the directory " + dir.string() + " does not exist");
  if (access(dir.c_str(), W_OK) != 0) throw BadArgument("--out", "the directory " + dir.string() + " is not writable");

  r.scenario = codec::load_scenario(o.scenario);
  const double duration = r.scenario.duration;
  r.from = o.from.value_or(0.0);
  r.to = o.to.value_or(duration);
  if (!std::isfinite(r.from) || r.from < 0.0) throw BadArgument("--from", "must be a time >= 0 s");
  if (r.from >= duration) throw BadArgument("--from", seconds(r.from) + " is not before the end of the run (" + seconds(duration) + ")");
  if (!std::isfinite(r.to) || r.to <= r.from) throw BadArgument("--to", "must be later than --from (" + seconds(r.from) + ")");
  if (r.to > duration) throw BadArgument("--to", seconds(r.to) + " is beyond the end of the run (" + seconds(duration) + ")");
  if ((r.to - r.from) / r.scenario.dt > kMaxRecordedSteps)
    throw BadArgument(o.to ? "--to" : "--from", "the window holds " + std::to_string(static_cast<long long>((r.to - r.from) / r.scenario.dt)) +
                                                   " steps, more than the 50 million a snapshot records; narrow it");
  return r;
}

/// Runs to the end of the window, recording every step from the last one before it starts, and
/// only the columns the panels read.
render::TrackColumns record(const Request& r, SimStatus& status) {
  const render::TrackColumnSet which = render::track_panel_columns(r.panels);
  Simulation sim(r.scenario);
  render::TrackColumns c;
  c.reserve(static_cast<std::size_t>((r.to - r.from) / r.scenario.dt) + 16, which);
  LightSample light;  // reused: light_sample() does not allocate, unlike sample()
  auto keep = [&] {
    // The healthy panel needs the estimates, which cost a pass over the adaptive state per step.
    if (which.health) {
      sim.light_sample(light);
      c.append(sim.point(), which, light.c[LightSample::healthy], light.c[LightSample::healthy_est]);
    } else {
      c.append(sim.point(), which);
    }
  };
  // Steps are at most dt apart, so this keeps the last step before the window as well: the curve
  // reaches the left edge. The loop stops after the first step at or past the window's end.
  const double keep_from = r.from - r.scenario.dt * (1.0 + 1e-9);
  if (sim.time() >= keep_from) keep();
  while (!sim.done() && sim.time() < r.to) {
    sim.step();
    if (sim.time() >= keep_from) keep();
  }
  status = sim.status();
  c.intervals = render::scenario_intervals(sim.scenario(), r.scenario.duration);
  if (status.state == RunState::diverged) c.intervals.push_back({render::Interval::Kind::fault, status.t, status.t, "diverged"});
  c.title = r.scenario.name;
  if (!r.scenario.description.empty()) c.title += " — " + r.scenario.description;
  return c;
}

/// Writes next to `out` and renames over it, so that a reader never sees half a PNG.
void write_atomically(const std::string& out, const std::vector<std::uint8_t>& bytes) {
  const std::string tmp = out + ".tmp-" + std::to_string(getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot create " + tmp + ": " + std::strerror(errno));
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() && std::fflush(f) == 0 &&
                  fsync(fileno(f)) == 0;
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(ok ? errno : err));
  }
  if (std::rename(tmp.c_str(), out.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + out + ": " + std::strerror(e));
  }
}

}  // namespace

int snapshot_command(const SnapshotOptions& o) {
  Request r;
  try {
    r = prepare(o);
  } catch (const BadArgument& e) {
    std::fprintf(stderr, "hstsim snapshot: %s: %s\n", e.field().c_str(), e.what());
    return 2;
  } catch (const codec::CodecError& e) {
    std::fprintf(stderr, "hstsim snapshot: %s%s%s\n", e.path().c_str(), e.path().empty() ? "" : ": ", e.what());
    return 2;
  }

  // The renderer first: without a GL context there is no point in simulating.
  std::unique_ptr<render::Renderer> renderer;
  try {
    renderer = render::make_renderer();
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "hstsim snapshot: cannot render: %s\n", e.what());
    return 1;
  }

  SimStatus status;
  std::vector<std::uint8_t> png;
  try {
    const render::TrackColumns columns = record(r, status);
    const render::Figure figure = render::build_track_figure(columns, r.panels, r.from, r.to);
    png = renderer->render_png(figure, r.render);
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "hstsim snapshot: render failed: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "hstsim snapshot: out of memory recording %s (narrow --from/--to)\n", r.scenario.name.c_str());
    return 1;
  }
  try {
    write_atomically(o.out, png);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hstsim snapshot: --out: %s\n", e.what());
    return 1;
  }
  if (status.state == RunState::diverged) {
    std::fprintf(stderr, "hstsim snapshot: %s diverged at t = %.6g s: %s (plotted up to there)\n", r.scenario.name.c_str(),
                 status.t, status.reason.c_str());
    return 1;
  }
  return 0;
}

}  // namespace hstsim::cli
