#pragma once
// Real-time pacing as a setting of the runner, not of the physics: maps wall time to the
// simulated time the run should have reached, at a speed factor, and re-anchors when the run
// falls too far behind (instead of sprinting to catch up) or when the speed changes. It reads no
// clock itself: every wall time is the caller's, so tests give it synthetic ones.

#include <chrono>

#include "engine/runtime/wall_clock.hpp"

namespace hstsim::runtime {

class Pacer {
 public:
  using Clock = WallClock;

  /// Simulated seconds per wall second; max = no pacing.
  void set_speed(double factor, bool max) {
    factor_ = factor;
    max_ = max;
  }
  double factor() const { return factor_; }
  bool max() const { return max_; }

  /// From now on, target(now + w) = sim_t + factor * w.
  void anchor(double sim_t, Clock::time_point now) {
    sim_anchor_ = sim_t;
    wall_anchor_ = now;
  }

  /// The simulated time the run should be at.
  double target(Clock::time_point now) const {
    return sim_anchor_ + factor_ * std::chrono::duration<double>(now - wall_anchor_).count();
  }

  /// When the run will be due to reach `sim_t`.
  Clock::time_point due(double sim_t) const {
    return wall_anchor_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>((sim_t - sim_anchor_) / factor_));
  }

  /// Re-anchors if the run lags by more than `max_lag_wall` seconds of wall time; returns true
  /// if it did (the run then continues at pace from where it is).
  bool resync_if_behind(double sim_t, Clock::time_point now, double max_lag_wall = 0.25) {
    if ((target(now) - sim_t) / factor_ <= max_lag_wall) return false;
    anchor(sim_t, now);
    return true;
  }

 private:
  double factor_ = 1.0;
  bool max_ = false;
  double sim_anchor_ = 0.0;
  Clock::time_point wall_anchor_{};
};

}  // namespace hstsim::runtime
