#pragma once
// The live server's snapshots (GET /api/snapshot.png): the render thread that owns the GL
// context, and the track plot's columns read from the runner's history.

#include <memory>

#include "engine/runtime/sim_runner.hpp"
#include "server/http/api.hpp"
#include "server/render/track_figure.hpp"

namespace hstsim::snapshot {

/// The live session over [from, to] (s; to <= from: the whole run so far) as a session track:
/// every run's history, read in one go, decimated to about `width_px` columns (its min/max
/// envelopes keep the peaks), each run named as loaded and marked when it diverged; the modes of
/// the scenario as loaded and every fault the session has (injected ones too, not
/// repaired-before-start ones); the title marked when run 0 diverged. Sets from/to to the window
/// it used.
render::SessionTrack history_track(const runtime::SimRunner& runner, double& from, double& to, int width_px);

/// The render service for `hstsim serve`, one for every session. Its thread creates the GL context
/// in the background; if no back end works, renders fail with the reason (500) and /api/health
/// says "none". A request draws its own runner (Request::runner), else `runner` (may be null).
std::unique_ptr<http::SnapshotService> make_render_service(const runtime::SimRunner* runner = nullptr);
inline std::unique_ptr<http::SnapshotService> make_render_service(const runtime::SimRunner& runner) {
  return make_render_service(&runner);
}

}  // namespace hstsim::snapshot
