#pragma once
// How long a tick's batch takes to leave for every client watching, measured without a lock per
// write: the tick holds one TickDelivery, shared by every session that queues its batch; a
// session lets go of it when its write of the batch's last frame completes (the bytes are with
// the kernel), when it drops the batch for a newer one, or when it closes. The last to let go
// reports the time since the tick was made. So the figure is the server's side of a viewer's
// lateness: what a client adds after that (reading its socket late) is not in it.

#include <functional>

#include "engine/runtime/wall_clock.hpp"

namespace hstsim::http {

class TickDelivery {
 public:
  /// `done` gets the time from now to the moment the last holder lets go; `clock` must outlive it.
  TickDelivery(const runtime::WallClock& clock, std::function<void(runtime::WallClock::duration)> done)
      : clock_(clock), made_(clock.now()), done_(std::move(done)) {}
  ~TickDelivery() {
    if (done_) done_(clock_.now() - made_);
  }
  TickDelivery(const TickDelivery&) = delete;
  TickDelivery& operator=(const TickDelivery&) = delete;

 private:
  const runtime::WallClock& clock_;
  const runtime::WallClock::time_point made_;
  const std::function<void(runtime::WallClock::duration)> done_;
};

}  // namespace hstsim::http
