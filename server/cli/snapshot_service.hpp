#pragma once
// The live server's snapshot renderer: the render thread that owns the GL context.

#include <memory>

#include "engine/runtime/sim_runner.hpp"
#include "server/http/api.hpp"

namespace hstsim::cli {

/// The render service for `hstsim serve`. Its thread creates the GL context in the background;
/// if no back end works, renders fail with the reason (500) and /api/health says "none".
std::unique_ptr<http::SnapshotService> make_snapshot_service(runtime::SimRunner& runner);

}  // namespace hstsim::cli
