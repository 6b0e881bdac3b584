#include "server/http/connection_deadline.hpp"

namespace hstsim::http {

void ConnectionDeadline::arm(DeadlineRule::Clock::time_point at, std::weak_ptr<void> owner) {
  rule_.armed(at);
  timer_.expires_at(at);  // cancels a wait for a later time; its handler sees operation_aborted
  timer_.async_wait([this, owner = std::move(owner)](beast::error_code ec) {
    if (ec) return;  // re-armed or destroyed: `this` may be gone, touch nothing
    // Held for the whole wake-up: the last other reference can go on another thread (a command's
    // completion dropped by the simulation thread), which must not destroy `this` meanwhile.
    if (const std::shared_ptr<void> alive = owner.lock()) on_wake(owner);
  });
}

void ConnectionDeadline::on_wake(const std::weak_ptr<void>& owner) {
  DeadlineRule::Clock::time_point next;
  if (!rule_.expired(DeadlineRule::Clock::now(), within_, next)) return arm(next, owner);
  // As tcp_stream does on a timeout: the pending read or write completes with an error and the
  // connection ends there.
  beast::error_code ignored;
  socket_.close(ignored);
}

}  // namespace hstsim::http
