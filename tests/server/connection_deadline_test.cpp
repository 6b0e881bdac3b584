// When a connection is cut (DeadlineRule), on made-up time points: the timer is armed once and
// left alone while the limit only moves later, re-armed for an earlier one, never cuts while the
// server works on an answer, and cuts at the limit. Over real sockets the same rule cuts slow
// and stuck clients: Resilience.SlowAndHalfOpenConnectionsDoNotBlockOthers and
// Resilience.StuckHttpReaderIsCutByTheWriteTimeout.

#include <gtest/gtest.h>

#include "server/http/connection_deadline.hpp"

namespace hstsim::http {
namespace {

using namespace std::chrono_literals;
using TP = DeadlineRule::Clock::time_point;

TEST(DeadlineRule, LaterLimitsLeaveTheTimerEarlierOnesRearmIt) {
  const TP t0{};
  DeadlineRule rule;
  EXPECT_TRUE(rule.limit(t0 + 15s)) << "not armed yet: arm it";
  rule.armed(t0 + 15s);
  // Requests keep coming: each moves the limit later, and the timer is left as it is.
  EXPECT_FALSE(rule.limit(t0 + 16s));
  EXPECT_FALSE(rule.limit(t0 + 20s));
  // It wakes at 15 s: the limit has moved on, so it waits again, for the limit.
  TP next{};
  EXPECT_FALSE(rule.expired(t0 + 15s, 15s, next));
  EXPECT_EQ(next, t0 + 20s);
  // A lingering close allows 2 s: earlier than the timer, which must be re-armed.
  EXPECT_TRUE(rule.limit(t0 + 12s));
}

TEST(DeadlineRule, CutsAtTheLimitAndNeverWhileTheServerWorks) {
  const TP t0{};
  DeadlineRule rule;
  rule.limit(t0 + 15s);
  rule.armed(t0 + 15s);
  TP next{};
  EXPECT_FALSE(rule.expired(t0 + 14s, 15s, next)) << "woken early: not yet";
  EXPECT_EQ(next, t0 + 15s);
  EXPECT_TRUE(rule.expired(t0 + 15s, 15s, next));

  // A render that takes longer than the limit: no cut while it works, a look again later.
  DeadlineRule busy;
  busy.limit(t0 + 15s);
  busy.armed(t0 + 15s);
  busy.suspend();
  EXPECT_FALSE(busy.expired(t0 + 15s, 15s, next));
  EXPECT_EQ(next, t0 + 30s);
  EXPECT_FALSE(busy.expired(t0 + 30s, 15s, next));
  // The answer is being written: a fresh limit, later than the timer, which is left as it is.
  EXPECT_FALSE(busy.limit(t0 + 50s));
  EXPECT_FALSE(busy.expired(t0 + 45s, 15s, next));
  EXPECT_EQ(next, t0 + 50s);
  EXPECT_TRUE(busy.expired(t0 + 50s, 15s, next));
  // Once cut, a new limit arms the timer afresh.
  EXPECT_TRUE(busy.limit(t0 + 70s));
}

}  // namespace
}  // namespace hstsim::http
