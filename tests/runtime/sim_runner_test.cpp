// The live runner: commands at step boundaries with answers, pacing against the wall clock,
// bounded queues, and a session export that `hstsim run` replays bit for bit.

#include "engine/runtime/sim_runner.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include "manual_clock.hpp"
#include "runner_test_support.hpp"
#include "paper_cases.hpp"

namespace hstsim::runtime {
namespace {

using namespace std::chrono_literals;


template <class Pred>
bool wait_for(Pred&& pred, std::chrono::milliseconds limit = 10s) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return pred();
}

TEST(SimRunner, StartsPausedAndSteps) {
  SimRunner r(fixtures::paper_case(2));
  EXPECT_FALSE(r.latest()->running);
  EXPECT_EQ(r.latest()->t, 0.0);
  const CommandResult res = call(r, Control{Control::Action::step, 250});
  EXPECT_TRUE(res.ok);
  EXPECT_NEAR(r.latest()->t, 0.25, 1e-12);
  EXPECT_EQ(r.latest()->steps, 250u);
}

#if defined(__linux__)
// The simulation thread carries its name, so that top -H, perf and the server benchmark (which
// reads its CPU time) can find it.
TEST(SimRunner, ItsThreadIsNamedHstsimSim) {
  const auto count_named = [] {
    int named = 0;
    for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
      std::ifstream comm(task.path() / "comm");
      std::string name;
      std::getline(comm, name);
      if (name == "hstsim-sim") ++named;
    }
    return named;
  };
  EXPECT_EQ(count_named(), 0);
  SimRunner r(fixtures::paper_case(2));
  // The thread names itself as it starts.
  EXPECT_TRUE(wait_for([&] { return count_named() == 1; }));
}
#endif

// The publication hook sees every snapshot latest() gives, once, on the worker, before any
// reader can (what it makes of it is there for the first), and a hook taken away is not called
// again once on_publish has returned.
TEST(SimRunner, PublishHookSeesEachSnapshotOnceUntilTakenAway) {
  SimRunner r(fixtures::paper_case(2));
  std::mutex mu;
  std::vector<std::shared_ptr<const Snapshot>> seen;
  std::vector<std::uint64_t> latest_then;
  r.on_publish([&](const std::shared_ptr<const Snapshot>& s) {
    std::lock_guard lk(mu);
    seen.push_back(s);
    latest_then.push_back(r.latest()->version);
  });
  const std::uint64_t before = r.latest()->version;
  call(r, Control{Control::Action::step, 10});
  call(r, Control{Control::Action::step, 20});
  {
    std::lock_guard lk(mu);
    ASSERT_EQ(seen.size(), 2u);
    EXPECT_EQ(seen[0]->version, before + 1);
    EXPECT_EQ(seen[0]->steps, 10u);
    EXPECT_EQ(seen[1], r.latest());
    EXPECT_EQ(latest_then, (std::vector<std::uint64_t>{before, before + 1})) << "readers saw it before the hook";
  }
  r.on_publish(nullptr);
  call(r, Control{Control::Action::step, 5});
  std::lock_guard lk(mu);
  EXPECT_EQ(seen.size(), 2u);
  EXPECT_EQ(r.latest()->steps, 35u);
}

TEST(SimRunner, RunsAtMaxSpeedAndPauses) {
  SimRunner r(fixtures::paper_case(2));
  call(r, Speed{1, true});
  call(r, Control{Control::Action::start});
  ASSERT_TRUE(wait_for([&] { return r.latest()->t > 50.0; }));
  call(r, Control{Control::Action::pause});
  const double t = r.latest()->t;
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(r.latest()->t, t);
  EXPECT_FALSE(r.latest()->running);
  EXPECT_GT(r.stats().steps, 50000u);
}

/// A runner whose wall clock is synthetic: it moves only when the test says, so pacing is
/// checked exactly; the real time a test takes (the machine's load) only bounds its patience.
class PacedRunner {
 public:
  explicit PacedRunner(Scenario sc) {
    RunnerOptions o;
    o.clock = &clock_;
    runner_ = std::make_unique<SimRunner>(std::move(sc), o);
  }
  SimRunner& runner() { return *runner_; }
  testing::ManualClock& clock() { return clock_; }
  /// Moves the clock by `d`, then waits until a snapshot shows the run at `target` (s).
  bool advance_to(WallClock::duration d, double target) {
    clock_.advance(d);
    return wait_for([&] { return runner_->latest()->t >= target - 1e-9; }, 20s);
  }

 private:
  testing::ManualClock clock_;
  std::unique_ptr<SimRunner> runner_;
};

TEST(SimRunnerPacing, FollowsTheClockAtItsSpeedNeverAhead) {
  PacedRunner p(fixtures::paper_case(1));
  SimRunner& r = p.runner();
  call(r, Speed{10, false});
  call(r, Control{Control::Action::start});
  const double dt = 1e-3;
  // 3 s of the clock in 20 ms ticks: 0.2 s of simulated time per tick at 10x.
  for (int i = 1; i <= 150; ++i) {
    const double target = 0.2 * i;
    ASSERT_TRUE(p.advance_to(20ms, target)) << "tick " << i << ": the run stays at " << r.latest()->t;
    ASSERT_LT(r.latest()->t, target + dt + 1e-9) << "tick " << i << ": ahead of the clock";
  }
  EXPECT_EQ(r.stats().pacing_resyncs, 0u);
  // Simulated over wall seconds over the last second of the clock: 10, to a step per second.
  EXPECT_NEAR(r.latest()->realtime_factor, 10.0, 10.0 * dt);
  EXPECT_NEAR(r.stats().realtime_factor, 10.0, 10.0 * dt);
}

TEST(SimRunnerPacing, OneTimesRealTimeIsOneSimulatedSecondPerSecond) {
  PacedRunner p(fixtures::paper_case(1));
  SimRunner& r = p.runner();
  call(r, Control{Control::Action::start});  // 1x is the default
  for (int i = 1; i <= 100; ++i) {
    ASSERT_TRUE(p.advance_to(25ms, 0.025 * i)) << i;
    ASSERT_LT(r.latest()->t, 0.025 * i + 1e-3 + 1e-9) << i;
  }
  EXPECT_NEAR(r.latest()->realtime_factor, 1.0, 1e-3);
}

TEST(SimRunnerPacing, ASpeedChangeTakesEffectFromWhereTheRunIs) {
  PacedRunner p(fixtures::paper_case(1));
  SimRunner& r = p.runner();
  call(r, Speed{100, false});
  call(r, Control{Control::Action::start});
  ASSERT_TRUE(p.advance_to(20ms, 2.0));
  const double t = r.latest()->t;
  call(r, Speed{2, false});
  for (int i = 1; i <= 25; ++i) {
    ASSERT_TRUE(p.advance_to(20ms, t + 0.04 * i)) << i;
    ASSERT_LT(r.latest()->t, t + 0.04 * i + 1e-3 + 1e-9) << i << ": 2x from the change on, not 100x";
  }
}

TEST(SimRunnerPacing, ALagOfMoreThanAQuarterSecondReanchorsInsteadOfSprinting) {
  PacedRunner p(fixtures::paper_case(1));
  SimRunner& r = p.runner();
  call(r, Control{Control::Action::start});
  ASSERT_TRUE(p.advance_to(20ms, 0.02));
  const double t = r.latest()->t;
  // The clock jumps a second (the machine stalled the runner): the run resumes from where it is.
  p.clock().advance(1s);
  ASSERT_TRUE(wait_for([&] { return r.stats().pacing_resyncs == 1; }, 20s));
  ASSERT_TRUE(p.advance_to(20ms, t + 0.02));
  EXPECT_LT(r.latest()->t, t + 0.02 + 1e-3 + 1e-9) << "it did not sprint to catch up the second";
  EXPECT_EQ(r.stats().pacing_resyncs, 1u);
  // Up to a quarter second behind, it catches up instead.
  const double t2 = r.latest()->t;
  ASSERT_TRUE(p.advance_to(200ms, t2 + 0.2));
  EXPECT_EQ(r.stats().pacing_resyncs, 1u);
}

TEST(SimRunnerPacing, ThePacingErrorIsMeasuredInWallMilliseconds) {
  PacedRunner p(fixtures::paper_case(1));
  SimRunner& r = p.runner();
  call(r, Speed{10, false});
  call(r, Control{Control::Action::start});
  // Ticks of 20.05 ms: the target falls between steps, so the run ends each burst up to one
  // step (1 ms simulated, 0.1 ms of wall time at 10x) past it, never more.
  for (int i = 1; i <= 40; ++i) ASSERT_TRUE(p.advance_to(std::chrono::microseconds(20050), 0.2005 * i)) << i;
  const double p99 = r.stats().pacing_p99_ms;
  EXPECT_GT(p99, 0.0);
  EXPECT_LE(p99, 0.1 + 1e-9);
}

TEST(SimRunnerPacing, PausedTheRunStaysWhateverTheClockDoes) {
  PacedRunner p(fixtures::paper_case(1));
  SimRunner& r = p.runner();
  call(r, Control{Control::Action::start});
  ASSERT_TRUE(p.advance_to(100ms, 0.1));
  call(r, Control{Control::Action::pause});
  const double t = r.latest()->t;
  const std::uint64_t steps = r.stats().steps;
  p.clock().advance(10s);
  call(r, Control{Control::Action::step, 1});  // a command through the loop: it has seen the clock move
  EXPECT_EQ(r.stats().steps, steps + 1);
  EXPECT_NEAR(r.latest()->t, t + 1e-3, 1e-12);
  EXPECT_EQ(r.latest()->realtime_factor, 0.0);
}

TEST(SimRunnerPacing, AtMaxSpeedTheClockDoesNotHoldTheRunBack) {
  Scenario sc = fixtures::paper_case(1);
  sc.duration = 30.0;
  PacedRunner p(sc);  // a clock that never moves
  SimRunner& r = p.runner();
  call(r, Speed{1, true});
  call(r, Control{Control::Action::start});
  ASSERT_TRUE(wait_for([&] { return r.latest()->status.state == RunState::finished; }, 20s));
  EXPECT_EQ(r.latest()->t, 30.0);
  EXPECT_FALSE(r.latest()->running);
  EXPECT_EQ(r.stats().steps, 30000u);
}

TEST(SimRunner, CommandsAreAnsweredWithTheirErrors) {
  SimRunner r(fixtures::paper_case(2));
  FaultSpec f;
  f.motor = 99;
  f.from = kNow;
  CommandResult bad = call(r, Command{InjectFault{f}});
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.error.path, "motor");
  f.motor = 4;
  f.force = constant_signal(1e5);
  CommandResult ok = call(r, Command{InjectFault{f}});
  ASSERT_TRUE(ok.ok) << ok.error.message;
  EXPECT_EQ(ok.fault_id, 4);  // the preset's three faults are 1..3
  EXPECT_EQ(r.latest()->sample.healthy_true, 15);
  CommandResult again = call(r, Command{InjectFault{f}});
  EXPECT_FALSE(again.ok);
  EXPECT_NE(again.error.message.find("already has fault 4"), std::string::npos);
  EXPECT_TRUE(call(r, Command{RepairFault{4}}).ok);
  EXPECT_EQ(r.latest()->sample.healthy_true, 16);
  EXPECT_FALSE(call(r, Command{RepairFault{77}}).ok);
}

TEST(SimRunner, QueueIsBounded) {
  RunnerOptions o;
  o.queue_capacity = 4;
  SimRunner r(fixtures::paper_case(1), o);
  // Keep the thread busy with a long step so the queue fills.
  std::atomic<int> answered{0};
  r.submit(Control{Control::Action::step, 2000000}, [&](const CommandResult&) { ++answered; });
  // Once the thread works on the step, the queue behind it holds at most its capacity.
  ASSERT_TRUE(wait_for([&] { return r.latest()->steps > 0; }));
  int accepted = 0;
  for (int i = 0; i < 50; ++i) accepted += r.submit(Control{Control::Action::pause}, [&](const CommandResult&) { ++answered; });
  EXPECT_LE(accepted, 4);
  EXPECT_GT(r.stats().queue_full, 0u);
  ASSERT_TRUE(wait_for([&] { return answered == accepted + 1; }, 20s));
}

TEST(SimRunner, EventsCarryModesFaultsAndCommands) {
  Scenario sc = fixtures::paper_case(2);
  SimRunner r(sc);
  call(r, Control{Control::Action::step, 620000});
  bool mode = false, fault = false, control = false;
  for (const RunnerEvent& e : r.events_since(0)) {
    mode |= e.kind == "mode" && e.id == 1;
    fault |= e.kind == "fault_start" && std::abs(e.t - 600.0) < 1e-9;
    control |= e.kind == "control";
  }
  EXPECT_TRUE(mode);
  EXPECT_TRUE(fault);
  EXPECT_TRUE(control);
}

TEST(SimRunner, ResetReturnsToTheLoadedScenario) {
  SimRunner r(fixtures::paper_case(2));
  call(r, Control{Control::Action::step, 1000});
  GainUpdate g;
  g.r2 = 3.0;
  call(r, Command{g});
  call(r, Control{Control::Action::reset});
  EXPECT_EQ(r.latest()->t, 0.0);
  EXPECT_EQ(r.latest()->controller.r2, 2.0);
  EXPECT_TRUE(r.export_session().schedule.empty());
}


/// Every channel the run fills, to the bit, but V2: the Lyapunov monitor's, which the live
/// history adds and a bare Simulation leaves NaN (the server's export test compares it).
void expect_same_channels(const LightSample& replayed, const HistoryColumns& live, std::size_t i) {
  ASSERT_EQ(live.xi, 2);
  for (int k = 0; k < LightSample::channels(live.xi); ++k) {
    if (k == LightSample::v2) continue;
    ASSERT_TRUE(same_bits(replayed.c[k], live.c[k][i]))
        << LightSample::name(k) << " at t = " << live.c[LightSample::t][i] << ": " << replayed.c[k] << " vs " << live.c[k][i];
  }
}

// Commands that arrive exactly at a recorded instant: the replay applies them as scheduled
// commands before it samples, so its sample there shows their effect, and the live history's
// must too.
TEST(SimRunner, CommandsAtARecordedInstantReplayAsRecorded) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 300;
  // Steps to reach t on the output grid (switching instants add steps between grid points).
  auto steps_to = [&](double from, double to) {
    Simulation probe(sc);
    std::uint64_t n = 0, base = 0;
    while (probe.time() < to - 1e-9) {
      if (probe.time() < from - 1e-9) ++base;
      probe.step();
      ++n;
    }
    return n - base;
  };
  SimRunner r(sc);
  call(r, Control{Control::Action::step, steps_to(0, 100)});
  ASSERT_EQ(r.latest()->t, 100.0);
  GainUpdate g;
  g.r2 = 2.5;
  ASSERT_TRUE(call(r, Command{g}).ok);
  call(r, Control{Control::Action::step, steps_to(100, 150)});
  ASSERT_EQ(r.latest()->t, 150.0);
  ASSERT_TRUE(call(r, stuck_motor_6_now()).ok);
  call(r, Control{Control::Action::step, steps_to(150, 200)});
  ASSERT_TRUE(call(r, Command{RepairFault{4}}).ok);
  call(r, Control{Control::Action::step, 10000});

  const Scenario exported = r.export_session();
  ASSERT_EQ(exported.schedule.size(), 3u);
  const HistoryColumns live = r.history(0.0, r.latest()->t, 1u << 30);
  Simulation replay(exported);
  LightSample s;
  std::size_t checked_instants = 0;
  for (std::size_t i = 0; i < live.size(); ++i) {
    const double t = live.c[LightSample::t][i];
    while (replay.time() < t - 1e-9) replay.step();
    ASSERT_TRUE(same_bits(replay.time(), t)) << replay.time() << " vs " << t;
    replay.light_sample(s);
    expect_same_channels(s, live, i);
    if (t == 100.0 || t == 150.0 || t == 200.0) ++checked_instants;
  }
  EXPECT_EQ(checked_instants, 3u);
}

// One run's stream rows are its history records: row for row and bit for bit, across a hand-over
// inside a long step command (every 4096 records) and a command at a recorded instant whose row
// had been handed over already (replaced in both).
TEST(SimRunner, TheStreamOfOneRunIsItsHistoryBitForBit) {
  Scenario sc = fixtures::paper_case(2);
  std::uint64_t to_50 = 0;  // steps to t = 50 s, a point of the output grid
  for (Simulation probe(sc); probe.time() < 50.0 - 1e-9; ++to_50) probe.step();
  RunnerOptions o;
  o.stream_max_samples = 1u << 20;  // nothing thinned
  SimRunner r(sc, o);
  call(r, Control{Control::Action::step, to_50});
  ASSERT_EQ(r.latest()->t, 50.0);
  const HistoryColumns before = r.history(50.0, 50.0, 10);
  ASSERT_TRUE(call(r, stuck_motor_6_now()).ok);
  call(r, Control{Control::Action::step, 1000});
  const StreamBatch b = r.take_stream();
  const HistoryColumns h = r.history(0.0, r.latest()->t, 1u << 30);
  ASSERT_EQ(b.skipped, 0u);
  ASSERT_EQ(b.samples.size(), h.size());
  ASSERT_GT(h.size(), 4096u + 100u);
  ASSERT_EQ(b.xi, h.xi);
  std::size_t at_50 = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    for (int k = 0; k < LightSample::channels(h.xi); ++k)
      ASSERT_TRUE(same_bits(b.samples[i].c[k], h.c[k][i]))
          << LightSample::name(k) << " at t = " << h.c[LightSample::t][i] << ": " << b.samples[i].c[k] << " vs " << h.c[k][i];
    if (h.c[LightSample::t][i] == 50.0) at_50 = i;
  }
  // The row at the fault's instant shows the fault in both.
  ASSERT_EQ(before.size(), 1u);
  EXPECT_NE(h.c[LightSample::F][at_50], before.c[LightSample::F][0]);
}

// A live session with commands at arbitrary step boundaries, exported and replayed headless:
// every history sample is the same to the bit.
TEST(SimRunner, ExportReplaysBitIdentical) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 700;
  SimRunner r(sc);
  call(r, Control{Control::Action::step, 100123});
  ASSERT_TRUE(call(r, stuck_motor_6_now()).ok);
  call(r, Control{Control::Action::step, 55555});
  GainUpdate g;
  g.r2 = 2.5;
  g.gamma_rho = 3e4;
  ASSERT_TRUE(call(r, Command{g}).ok);
  FaultSpec later;
  later.motor = 9;
  later.from = 640.0;
  later.kind = FaultSpec::Kind::lock_in_place;
  ASSERT_TRUE(call(r, Command{InjectFault{later}}).ok);
  call(r, Speed{1, true});
  call(r, Control{Control::Action::start});
  ASSERT_TRUE(wait_for([&] { return r.latest()->t > 400.0; }, 30s));
  call(r, Control{Control::Action::pause});
  ASSERT_TRUE(call(r, Command{RepairFault{4}}).ok);
  call(r, Control{Control::Action::step, 250000});
  const double t_end = r.latest()->t;
  ASSERT_GT(t_end, 650.0);

  const Scenario exported = r.export_session();
  ASSERT_TRUE(validate(exported).empty());
  ASSERT_EQ(exported.schedule.size(), 4u);
  // Replay headless, collecting the samples at the history's instants.
  const HistoryColumns live = r.history(599.0, t_end, 1u << 30);
  ASSERT_GT(live.size(), 1000u);
  Simulation replay(exported);
  LightSample s;
  std::size_t i = 0, compared = 0;
  while (!replay.done() && i < live.size()) {
    const double t = live.c[LightSample::t][i];
    while (replay.time() < t - 1e-9) replay.step();
    ASSERT_TRUE(same_bits(replay.time(), t)) << replay.time() << " vs " << t;
    replay.light_sample(s);
    expect_same_channels(s, live, i);
    ++i;
    ++compared;
  }
  EXPECT_EQ(compared, live.size());
}

}  // namespace
}  // namespace hstsim::runtime
