#pragma once
// The wall clock that real-time behaviour is measured against: the runner's pacing, its snapshot
// rate and real-time factor, the server's 30 Hz stream. In production it is the steady clock; a
// test passes a synthetic one that moves only when told (tests/runtime/manual_clock.hpp), so that
// pacing and batching are checked exactly, however loaded the machine is.

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace hstsim::runtime {

class WallClock {
 public:
  using time_point = std::chrono::steady_clock::time_point;
  using duration = std::chrono::steady_clock::duration;

  virtual ~WallClock() = default;
  virtual time_point now() const = 0;
  /// Blocks on `cv` (whose mutex `lock` holds) until `deadline` on this clock, a notification or
  /// a spurious wake-up, whichever comes first; the caller re-checks what it waits for.
  virtual void wait_until(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, time_point deadline) const = 0;

  /// std::chrono::steady_clock.
  static const WallClock& steady();
};

}  // namespace hstsim::runtime
