#include "engine/runtime/wall_clock.hpp"

namespace hstsim::runtime {

namespace {

class SteadyClock final : public WallClock {
 public:
  time_point now() const override { return std::chrono::steady_clock::now(); }
  void wait_until(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, time_point deadline) const override {
    cv.wait_until(lock, deadline);
  }
};

}  // namespace

const WallClock& WallClock::steady() {
  static const SteadyClock clock;
  return clock;
}

}  // namespace hstsim::runtime
