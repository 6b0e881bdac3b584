#pragma once
// A fixed rate on a wall clock: each tick one period after the previous one was due, so that the
// rate holds whatever a tick costs; a schedule more than a period behind starts again from now
// (late ticks are dropped, not sent in a burst).

#include "engine/runtime/wall_clock.hpp"

namespace hstsim::http {

class TickSchedule {
 public:
  TickSchedule(const runtime::WallClock& clock, double hz);
  /// When the next tick is due.
  runtime::WallClock::time_point next();

 private:
  const runtime::WallClock& clock_;
  const runtime::WallClock::duration period_;
  runtime::WallClock::time_point due_;
};

}  // namespace hstsim::http
