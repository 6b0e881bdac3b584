#pragma once
// Test support: a synthetic wall clock that moves only when the test says so. Waiting on it
// returns after at most a millisecond of real time (a spurious wake-up for the waiter, which
// re-reads the clock), so a runner on this clock does exactly what the synthetic time asks,
// however slow or loaded the machine is; only how long the test takes depends on the machine.

#include <atomic>

#include "engine/runtime/wall_clock.hpp"

namespace hstsim::runtime::testing {

class ManualClock final : public WallClock {
 public:
  /// Starts an hour after the clock's epoch, so that "a second ago" is a valid time too.
  ManualClock() : ticks_(std::chrono::duration_cast<duration>(std::chrono::hours(1)).count()) {}

  time_point now() const override { return time_point(duration(ticks_.load())); }
  void advance(duration d) { ticks_ += d.count(); }
  /// Moves to `t` (never backwards).
  void set(time_point t) {
    duration::rep want = t.time_since_epoch().count(), have = ticks_.load();
    while (want > have && !ticks_.compare_exchange_weak(have, want)) {
    }
  }
  void wait_until(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, time_point deadline) const override {
    if (now() >= deadline) return;
    cv.wait_for(lock, std::chrono::milliseconds(1));
  }

 private:
  std::atomic<duration::rep> ticks_;
};

}  // namespace hstsim::runtime::testing
