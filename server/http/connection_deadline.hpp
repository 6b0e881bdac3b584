#pragma once
// A time limit on a connection's reads and writes that costs no timer operation per request.
// Beast's tcp_stream arms a timer for every read and every write and cancels it when the
// operation completes: a timer-queue insertion, a removal and a cancelled wait whose handler
// still runs, twice per request on a keep-alive connection. Here a read or a write only moves a
// time point; one timer per connection wakes when the limit could first have passed, waits
// again if the limit has moved on since, and closes the socket when it has not.

#include <chrono>
#include <memory>

#include "server/http/beast.hpp"

namespace hstsim::http {

/// When a connection is due to be cut, without the timer: plain time points, so that the rule
/// is tested without waiting.
class DeadlineRule {
 public:
  using Clock = std::chrono::steady_clock;

  /// The connection must make progress by `at`. A later limit than the timer's leaves the timer
  /// as it is; an earlier one (a short lingering close) needs it re-armed: returns true then.
  bool limit(Clock::time_point at) {
    limit_ = at;
    suspended_ = false;
    return at < wake_;
  }
  /// No limit while the server works on an answer (a render, a replay): the client is waiting
  /// for us, not the other way round.
  void suspend() { suspended_ = true; }

  /// At a wake-up at `now`: true when the limit has passed (cut the connection); otherwise the
  /// next wake-up, in `next`. While suspended, the timer looks again one `recheck` later.
  bool expired(Clock::time_point now, Clock::duration recheck, Clock::time_point& next) {
    if (!suspended_ && now >= limit_) {
      wake_ = Clock::time_point::max();
      return true;
    }
    next = wake_ = suspended_ ? now + recheck : limit_;
    return false;
  }
  /// The timer is about to be armed for `at`.
  void armed(Clock::time_point at) { wake_ = at; }

 private:
  Clock::time_point limit_ = Clock::time_point::max();
  Clock::time_point wake_ = Clock::time_point::max();  // when the timer fires; max: not armed
  bool suspended_ = false;
};

/// The rule with its timer, for one socket. The timer's waits hold the owner weakly: a connection
/// that is done (closed, or its socket handed to a WebSocket session) goes away as soon as its
/// last read or write has, and the timer with it.
class ConnectionDeadline {
 public:
  ConnectionDeadline(const net::any_io_executor& ex, tcp::socket& socket) : timer_(ex), socket_(socket) {}

  /// `owner` keeps the socket alive: an object of a std::enable_shared_from_this class, owned by
  /// a shared_ptr. Only a limit earlier than the timer's arms it (the first one, a lingering
  /// close); only then is the owner's weak pointer taken: a read or a write that merely moves the
  /// limit costs no reference count. Called on the socket's executor, as is everything here.
  /// `now`: the caller's reading of the clock, when it has one already.
  template <class Owner>
  void expires_after(DeadlineRule::Clock::duration within, Owner& owner,
                     DeadlineRule::Clock::time_point now = DeadlineRule::Clock::now()) {
    within_ = within;
    const auto at = now + within;
    if (rule_.limit(at)) arm(at, owner.weak_from_this());
  }
  void suspend() { rule_.suspend(); }

 private:
  void arm(DeadlineRule::Clock::time_point at, std::weak_ptr<void> owner);
  void on_wake(const std::weak_ptr<void>& owner);

  net::steady_timer timer_;
  tcp::socket& socket_;
  DeadlineRule rule_;
  DeadlineRule::Clock::duration within_{};
};

}  // namespace hstsim::http
