// A tick's delivery time is reported once, by the last of its holders to let go, as the time
// since the tick was made, on a synthetic clock.

#include "server/http/tick_delivery.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "manual_clock.hpp"

namespace hstsim::http {
namespace {

using namespace std::chrono_literals;

TEST(TickDelivery, TheLastHolderReportsTheTimeSinceTheTick) {
  runtime::testing::ManualClock clock;
  std::vector<runtime::WallClock::duration> reported;
  auto tick = std::make_shared<const TickDelivery>(clock, [&](runtime::WallClock::duration d) { reported.push_back(d); });
  std::shared_ptr<const TickDelivery> fast = tick, slow = tick;
  tick.reset();  // the broadcast has handed it to its sessions
  clock.advance(3ms);
  fast.reset();
  EXPECT_TRUE(reported.empty()) << "a session still holds it";
  clock.advance(40ms);
  slow.reset();
  ASSERT_EQ(reported.size(), 1u);
  EXPECT_EQ(reported[0], runtime::WallClock::duration(43ms));
}

}  // namespace
}  // namespace hstsim::http
