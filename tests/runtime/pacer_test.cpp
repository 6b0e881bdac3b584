// The pacer against synthetic wall times: where the run should be at a speed, when a step is
// due, re-anchoring on a speed change, and re-anchoring (not sprinting) when the run lags.

#include "engine/runtime/pacer.hpp"

#include <gtest/gtest.h>

namespace hstsim::runtime {
namespace {

using namespace std::chrono_literals;
using T = WallClock::time_point;

const T t0 = T(1h);

TEST(Pacer, TargetAdvancesAtTheSpeedFromTheAnchor) {
  Pacer p;
  p.set_speed(10.0, false);
  p.anchor(5.0, t0);
  EXPECT_DOUBLE_EQ(p.target(t0), 5.0);
  EXPECT_DOUBLE_EQ(p.target(t0 + 100ms), 6.0);
  EXPECT_DOUBLE_EQ(p.target(t0 + 2s), 25.0);
  p.set_speed(1.0, false);
  p.anchor(25.0, t0 + 2s);  // what the runner does on a speed command
  EXPECT_DOUBLE_EQ(p.target(t0 + 3s), 26.0);
}

TEST(Pacer, DueIsTheInverseOfTarget) {
  Pacer p;
  p.set_speed(50.0, false);
  p.anchor(100.0, t0);
  EXPECT_EQ(p.due(100.0), t0);
  EXPECT_EQ(p.due(101.0), t0 + 20ms);
  // To the clock's resolution: 1 ns of wall time is 50 ns simulated at 50x.
  for (const std::chrono::milliseconds w : {1ms, 33ms, 999ms, 7000ms})
    EXPECT_NEAR(p.target(p.due(p.target(t0 + w))), p.target(t0 + w), 50e-9);
}

TEST(Pacer, ALagUpToAQuarterSecondIsCaughtUp) {
  Pacer p;
  p.set_speed(2.0, false);
  p.anchor(0.0, t0);
  // 250 ms of wall time behind at 2x: 0.5 s of simulated time.
  EXPECT_FALSE(p.resync_if_behind(0.5, t0 + 500ms));
  EXPECT_DOUBLE_EQ(p.target(t0 + 500ms), 1.0) << "the run is to catch up";
  EXPECT_FALSE(p.resync_if_behind(1.5, t0 + 500ms)) << "ahead is never a lag";
}

TEST(Pacer, ALongerLagReanchorsWhereTheRunIs) {
  Pacer p;
  p.set_speed(2.0, false);
  p.anchor(0.0, t0);
  EXPECT_TRUE(p.resync_if_behind(0.4, t0 + 500ms));  // 300 ms behind
  EXPECT_DOUBLE_EQ(p.target(t0 + 500ms), 0.4) << "no sprint to catch up";
  EXPECT_DOUBLE_EQ(p.target(t0 + 1500ms), 2.4) << "then at pace from there";
  EXPECT_TRUE(p.resync_if_behind(0.0, t0 + 2s, 0.1)) << "the tolerance is the caller's";
}

TEST(Pacer, MaxSpeedIsASettingBesideTheFactor) {
  Pacer p;
  p.set_speed(7.0, true);
  EXPECT_TRUE(p.max());
  EXPECT_EQ(p.factor(), 7.0);
  p.set_speed(3.0, false);
  EXPECT_FALSE(p.max());
}

}  // namespace
}  // namespace hstsim::runtime
