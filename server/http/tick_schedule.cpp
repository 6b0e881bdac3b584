#include "server/http/tick_schedule.hpp"

#include <chrono>

namespace hstsim::http {

TickSchedule::TickSchedule(const runtime::WallClock& clock, double hz)
    : clock_(clock),
      period_(std::chrono::duration_cast<runtime::WallClock::duration>(std::chrono::duration<double>(1.0 / hz))),
      due_(clock.now()) {}

runtime::WallClock::time_point TickSchedule::next() {
  const auto now = clock_.now();
  due_ += period_;
  if (due_ + period_ < now) due_ = now;
  return due_;
}

}  // namespace hstsim::http
