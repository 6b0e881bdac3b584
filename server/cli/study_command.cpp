#include "server/cli/study_command.hpp"

#include <sched.h>

#include <algorithm>
#include <csignal>
#include <memory>
#include <thread>

namespace hstsim::cli {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) { g_stop.store(true); }

}  // namespace

const std::atomic<bool>* stop_flag() { return &g_stop; }

void catch_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int usable_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

std::string duration_text(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

void print_errors(const char* cmd, const Refusal& e) {
  for (const Error& err : e.errors()) std::fprintf(stderr, "hstsim %s: %s\n", cmd, to_string(err).c_str());
}

std::function<render::Renderer*()> lazy_renderer(const char* cmd) {
  auto holder = std::make_shared<std::unique_ptr<render::Renderer>>();
  auto tried = std::make_shared<bool>(false);
  return [holder, tried, cmd]() -> render::Renderer* {
    if (!*tried) {
      *tried = true;
      try {
        *holder = render::make_renderer();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "hstsim %s: %s\n", cmd, e.what());
      }
    }
    return holder->get();
  };
}

}  // namespace hstsim::cli
