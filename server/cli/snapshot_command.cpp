// hstsim snapshot: run a scenario headless, recording every step (snapshot::record_session), and
// render the track plot to PNG off-screen. This file checks the arguments and wires the pieces.
// A comparison ("compare" in the file, or --compare) is a session of several runs, stepped in
// lockstep, each recorded as it runs alone, and drawn together.
//
// Exit status: 2 for bad arguments or a bad scenario (one line naming the field, nothing
// written) or when the render module is not installed (naming it); 1 when no renderer can be created or drawing fails (nothing written), or when the
// run (in a comparison: any run) diverged (the plot up to the divergence is written, marked "diverged", as `hstsim run`
// writes its trace); 0 otherwise. The PNG appears atomically: written to a temporary file in the
// same directory, then renamed over --out.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "server/cli/cli_options.hpp"
#include "server/codec/json_reader.hpp"
#include "engine/plugin/plugin_library.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/module/module_loader.hpp"
#include "server/render/renderer.hpp"
#include "server/render/track_figure.hpp"
#include "server/snapshot/atomic_file.hpp"
#include "server/snapshot/track_recording.hpp"

namespace hstsim::cli {

namespace {

struct Request {
  std::vector<runtime::CompareRun> runs;  // the session: one unnamed run, or a comparison's runs
  std::vector<render::TrackPanel> panels;
  render::RenderOptions render;
  double from = 0.0, to = 0.0;  // s
};

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

/// Every check that can fail before anything runs; throws Refusal naming the option or field.
Request prepare(const SnapshotOptions& o) {
  Request r;
  std::vector<Error> refused;
  const render::SnapshotLook look = render::read_snapshot_look(o.look, refused);
  if (!refused.empty()) throw Refusal("--" + refused.front().path, refused.front().message);
  r.panels = look.panels;
  r.render = look.render;

  const std::filesystem::path out(o.out);
  if (o.out.empty()) throw Refusal("--out", "no file name");
  std::error_code ec;
  if (std::filesystem::is_directory(out, ec)) throw Refusal("--out", o.out + " is a directory");
  const std::filesystem::path dir = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir, ec)) throw Refusal("--out", "the directory " + dir.string() + " does not exist");
  if (access(dir.c_str(), W_OK) != 0) throw Refusal("--out", "the directory " + dir.string() + " is not writable");

  // The file is read once; a comparison's runs differ only in their controllers.
  codec::ScenarioRequest request;
  request.source = o.scenario;
  request.compare = o.compare;
  request.plugins = load_plugin_library;
  r.runs = codec::runs_of(codec::load_scenario_request(request));
  const Scenario& base = r.runs.front().scenario;
  const double duration = base.duration;
  r.from = o.from.value_or(0.0);
  r.to = o.to.value_or(duration);
  if (!std::isfinite(r.from) || r.from < 0.0) throw Refusal("--from", "must be a time >= 0 s");
  if (r.from >= duration) throw Refusal("--from", seconds(r.from) + " is not before the end of the run (" + seconds(duration) + ")");
  if (!std::isfinite(r.to) || r.to <= r.from) throw Refusal("--to", "must be later than --from (" + seconds(r.from) + ")");
  if (r.to > duration) throw Refusal("--to", seconds(r.to) + " is beyond the end of the run (" + seconds(duration) + ")");
  const double steps = (r.to - r.from) / base.dt;
  const double runs = static_cast<double>(r.runs.size());
  if (steps * runs > snapshot::kMaxRecordedSteps) {
    const std::string held = std::to_string(static_cast<long long>(steps)) + " steps" +
                             (r.runs.size() > 1 ? " for each of " + std::to_string(r.runs.size()) + " runs" : "");
    throw Refusal(o.to ? "--to" : "--from", "the window holds " + held + ", more than the 50 million a snapshot records; narrow it");
  }
  return r;
}

}  // namespace

int snapshot_command(const SnapshotOptions& o) {
  Request r;
  try {
    r = prepare(o);
  } catch (const Refusal& e) {
    std::fprintf(stderr, "hstsim snapshot: %s\n", to_string(e.error()).c_str());
    return 2;
  }

  // The renderer first: without a GL context there is no point in simulating.
  std::unique_ptr<render::Renderer> renderer;
  try {
    renderer = render::make_renderer();
  } catch (const module::MissingModule& e) {  // an incomplete installation: nothing rendered here ever
    std::fprintf(stderr, "hstsim snapshot: cannot render: %s\n", e.what());
    return 2;
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "hstsim snapshot: cannot render: %s\n", e.what());
    return 1;
  }

  std::vector<SimStatus> status;  // per run recorded
  std::vector<std::uint8_t> png;
  try {
    snapshot::SessionRecording rec = snapshot::record_session(r.runs, r.panels, r.from, r.to);
    status = rec.status;
    const render::Figure figure = render::build_track_figure(rec.track, r.panels, r.from, r.to);
    png = renderer->render_png(figure, r.render);
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "hstsim snapshot: render failed: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "hstsim snapshot: out of memory recording %s (narrow --from/--to)\n", r.runs.front().scenario.name.c_str());
    return 1;
  }
  try {
    snapshot::write_file_atomically(o.out, png);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hstsim snapshot: --out: %s\n", e.what());
    return 1;
  }
  bool diverged = false;
  for (std::size_t i = 0; i < status.size(); ++i) {
    if (status[i].state != RunState::diverged) continue;
    diverged = true;
    const std::string who = r.runs[i].scenario.name + (r.runs[i].name.empty() ? "" : " (run " + r.runs[i].name + ")");
    std::fprintf(stderr, "hstsim snapshot: %s diverged at t = %.6g s: %s (plotted up to there)\n", who.c_str(), status[i].t,
                 status[i].reason.c_str());
  }
  return diverged ? 1 : 0;
}

}  // namespace hstsim::cli
