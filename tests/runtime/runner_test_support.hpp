#pragma once
// What the runner's tests share: a command answered synchronously, bitwise equality.

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <future>

#include "engine/runtime/sim_runner.hpp"

namespace hstsim::runtime {

/// Submits and waits for the answer (tests only: handlers never wait). The limit only turns a
/// hang into a failure: it is sized for a step command of a million steps in a sanitizer build on
/// a loaded machine, and no test measures time with it.
inline CommandResult call(SimRunner& r, RunnerCommand c) {
  std::promise<CommandResult> p;
  auto f = p.get_future();
  EXPECT_TRUE(r.submit(std::move(c), [&](const CommandResult& res) { p.set_value(res); }));
  EXPECT_EQ(f.wait_for(std::chrono::seconds(60)), std::future_status::ready);
  return f.get();
}

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// The fault the tests inject live: motor 6 stuck at 120 kN from the run's present time.
inline Command stuck_motor_6_now() {
  FaultSpec stuck;
  stuck.motor = 6;
  stuck.from = kNow;
  stuck.force = constant_signal(1.2e5);
  return InjectFault{stuck};
}

}  // namespace hstsim::runtime
