#pragma once
// What the long study commands (`hstsim batch`, `hstsim tune`) share: the clean stop on
// SIGINT/SIGTERM, the cores to use, the time format of the ETA, the exit status of a refusal,
// and the renderer of the plots.

#include <atomic>
#include <cstdio>
#include <functional>
#include <string>

#include "engine/core/error.hpp"
#include "server/render/renderer.hpp"

namespace hstsim::cli {

/// Set by SIGINT or SIGTERM once catch_stop_signals() is in place.
const std::atomic<bool>* stop_flag();

/// SIGINT and SIGTERM (Ctrl-C; a cluster's time limit) stop the command cleanly; a second one
/// kills the process as usual (SA_RESETHAND).
void catch_stop_signals();

/// The cores this process may run on (a Slurm or container cpuset counts, the machine's size not).
int usable_cores();

/// "m:ss", or "h:mm:ss" from an hour.
std::string duration_text(double s);

void print_errors(const char* cmd, const Refusal& e);

/// One renderer, made when the first plot is due; null (and said why) when none works here.
std::function<render::Renderer*()> lazy_renderer(const char* cmd);

/// Runs `f`, turning a refusal into its lines and exit status 2, any other failure into 1.
template <class F>
int guarded(const char* cmd, F&& f) {
  try {
    return f();
  } catch (const Refusal& e) {
    print_errors(cmd, e);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hstsim %s: %s\n", cmd, e.what());
    return 1;
  }
}

}  // namespace hstsim::cli
