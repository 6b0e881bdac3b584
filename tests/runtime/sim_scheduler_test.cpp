// Many runners on one pool of workers: every paced session reaches the simulated time its clock
// says on a pool of fewer threads than sessions, max-speed sessions get only what the paced ones
// leave, stopping a runner waits for its slice in progress, and runners come and go while others
// step (run under ThreadSanitizer too). Pacing is checked on a synthetic clock, by simulated
// times: the machine's load changes only how long a test takes.

#include "engine/runtime/sim_scheduler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "engine/runtime/sim_runner.hpp"
#include "manual_clock.hpp"
#include "paper_cases.hpp"
#include "runner_test_support.hpp"

namespace hstsim::runtime {
namespace {

using namespace std::chrono_literals;

template <class Pred>
bool wait_for(Pred&& pred, std::chrono::milliseconds limit = 20s) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return pred();
}

constexpr double kDt = 1e-3;  // paper_case's step

std::unique_ptr<SimRunner> runner_on(SimScheduler& s, Scenario sc = fixtures::paper_case(1)) {
  RunnerOptions o;
  o.scheduler = &s;
  return std::make_unique<SimRunner>(std::move(sc), o);
}

TEST(SimScheduler, DefaultsToOneWorkerPerCore) {
  SimScheduler s;
  EXPECT_EQ(s.threads(), std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_EQ(SimScheduler(3).threads(), 3u);
}

TEST(SimScheduler, ARunnerPacesAgainstItsSchedulersClock) {
  testing::ManualClock clock, other;
  SimScheduler s(1, clock);
  RunnerOptions o;
  o.scheduler = &s;
  o.clock = &other;
  EXPECT_THROW(SimRunner(fixtures::paper_case(1), o), std::invalid_argument) << "the pool waits on its own clock only";
  o.clock = &clock;
  SimRunner same(fixtures::paper_case(1), o);
  EXPECT_TRUE(call(same, Control{Control::Action::step, 3}).ok);
}

// Eight sessions at four speeds on two workers: after every tick of the clock each one is where
// its own speed says, to a step, and never ahead.
TEST(SimScheduler, PacedSessionsOnTwoWorkersEachReachTheirDueTime) {
  testing::ManualClock clock;
  SimScheduler s(2, clock);
  const double speeds[] = {1, 2, 5, 10, 1, 2, 5, 10};
  std::vector<std::unique_ptr<SimRunner>> runners;
  for (double v : speeds) {
    runners.push_back(runner_on(s));
    call(*runners.back(), Speed{v, false});
    call(*runners.back(), Control{Control::Action::start});
  }
  for (int k = 1; k <= 100; ++k) {
    clock.advance(20ms);
    for (std::size_t i = 0; i < runners.size(); ++i) {
      const double target = speeds[i] * 0.02 * k;
      ASSERT_TRUE(wait_for([&] { return runners[i]->latest()->t >= target - 1e-9; }))
          << "tick " << k << ", session " << i << " at " << speeds[i] << "x stays at " << runners[i]->latest()->t;
      ASSERT_LT(runners[i]->latest()->t, target + kDt + 1e-9) << "tick " << k << ", session " << i << ": ahead of the clock";
    }
  }
  for (std::size_t i = 0; i < runners.size(); ++i) {
    EXPECT_EQ(runners[i]->stats().pacing_resyncs, 0u) << i;
    EXPECT_NEAR(runners[i]->latest()->realtime_factor, speeds[i], speeds[i] * kDt) << i;
  }
}

/// A task that records the yield_by of each of its slices and asks for the next one as told.
struct RecordingTask : SimScheduler::Task {
  std::function<SimScheduler::Next()> next;
  std::mutex mu;
  std::vector<WallClock::time_point> told;
  SimScheduler::Next run_slice(WallClock::time_point yield_by) override {
    {
      std::lock_guard lk(mu);
      told.push_back(yield_by);
    }
    std::this_thread::sleep_for(100us);
    return next();
  }
  std::vector<WallClock::time_point> seen() {
    std::lock_guard lk(mu);
    return told;
  }
};

// A max-speed slice is told when the next queued task falls due, and a lone one that nothing
// is: its burst then ends by that time even if the clock moved between its choice and its start.
TEST(SimScheduler, AMaxSpeedSliceIsToldWhenTheNextTaskFallsDue) {
  testing::ManualClock clock;
  SimScheduler s(1, clock);
  const auto due = clock.now() + 10ms;
  RecordingTask paced, fast;
  paced.next = [&] { return SimScheduler::Next::at_time(due); };
  fast.next = [] { return SimScheduler::Next::max_speed(); };
  s.add(paced);
  ASSERT_TRUE(wait_for([&] { return paced.seen().size() == 1; }));
  s.add(fast);
  ASSERT_TRUE(wait_for([&] { return fast.seen().size() >= 3; }));
  for (const auto& t : fast.seen()) EXPECT_EQ(t, due) << "the paced task is queued at " << due.time_since_epoch().count();
  s.remove(paced);
  const std::size_t before = fast.seen().size();
  ASSERT_TRUE(wait_for([&] { return fast.seen().size() >= before + 3; }));
  EXPECT_EQ(fast.seen().back(), WallClock::time_point::max()) << "nothing else is queued";
  s.remove(fast);
}

// A task woken again as soon as each slice ends (a client that sends each command on the
// answer to the previous one) is due now, not ahead of every other due task: a paced task whose
// time has come runs next, instead of waiting for the stream of commands to stop.
TEST(SimScheduler, ATaskWokenOverAndOverDoesNotStarveAPacedTaskThatIsDue) {
  testing::ManualClock clock;
  SimScheduler s(1, clock);
  const auto due = clock.now() + 10ms;
  constexpr int kAdvanceAt = 5, kSlices = 200;
  std::atomic<int> busy_slices{0}, busy_at_paced{-1};
  RecordingTask paced, busy;
  paced.next = [&] {
    if (paced.seen().size() == 1) return SimScheduler::Next::at_time(due);
    busy_at_paced = busy_slices.load();
    return SimScheduler::Next::when_woken();
  };
  busy.next = [&] {
    const int n = ++busy_slices;
    if (n == kAdvanceAt) clock.advance(20ms);  // the paced task is due from here on
    if (n < kSlices) s.wake(busy);
    return SimScheduler::Next::when_woken();
  };
  s.add(paced);
  ASSERT_TRUE(wait_for([&] { return paced.seen().size() == 1; }));
  s.add(busy);
  ASSERT_TRUE(wait_for([&] { return paced.seen().size() == 2 && busy_slices.load() == kSlices; }));
  EXPECT_EQ(busy_at_paced.load(), kAdvanceAt) << "the paced task waited behind the woken one's slices";
  s.remove(paced);
  s.remove(busy);
}

/// Stops a runner while the clock moves, also when a test fails half-way: a burst in progress
/// ends only once the clock passes its end.
struct StopWhileTicking {
  SimRunner& runner;
  testing::ManualClock& clock;
  ~StopWhileTicking() {
    std::atomic<bool> stopped{false};
    std::thread ticker([&] {
      while (!stopped) {
        clock.advance(1ms);
        std::this_thread::sleep_for(1ms);
      }
    });
    runner.stop();
    stopped = true;
    ticker.join();
  }
};

// Two sessions at max speed and one at 1x on a single worker. A max-speed slice lasts until the
// clock passes its burst or the paced session falls due, so on this clock, which moves only
// between ticks, each one holds the worker until the next tick: if the second took its turn
// before the paced session did, or a slice chosen just before a tick began after it (and so
// measured its burst from the new time), the paced one would miss a tick. It reaches each tick's
// time before the clock moves again, and both max-speed sessions still advance.
TEST(SimScheduler, MaxSpeedSessionsGetOnlyWhatThePacedOnesLeave) {
  testing::ManualClock clock;
  SimScheduler s(1, clock);
  Scenario long_run = fixtures::paper_case(1);
  long_run.duration = 1e6;
  auto fast1 = runner_on(s, long_run), fast2 = runner_on(s, long_run);
  auto paced = runner_on(s);
  // A max-speed slice in progress when a check fails would hold teardown until the clock moves.
  StopWhileTicking stop1{*fast1, clock}, stop2{*fast2, clock};
  call(*paced, Control{Control::Action::start});  // at 1x from t = 0, now
  const auto t0 = clock.now();
  const auto due = [&] { return std::chrono::duration<double>(clock.now() - t0).count(); };
  for (SimRunner* r : {fast1.get(), fast2.get()}) call(*r, Speed{1, true});
  for (SimRunner* r : {fast1.get(), fast2.get()}) r->submit(Control{Control::Action::start});
  // The first start holds the worker until the clock moves: move it until both run.
  ASSERT_TRUE(wait_for([&] {
    clock.advance(1ms);
    return fast1->latest()->running && fast2->latest()->running;
  }));
  std::uint64_t fast_steps = 0;
  for (int k = 1; k <= 60; ++k) {
    clock.advance(20ms);
    const double target = due();
    ASSERT_TRUE(wait_for([&] { return paced->latest()->t >= target - 1e-9; }))
        << "tick " << k << ": the paced session stays at " << paced->latest()->t << " of " << target << " behind the max-speed ones";
    ASSERT_LT(paced->latest()->t, target + kDt + 1e-9) << "tick " << k;
    if (k % 10 == 0) {
      const std::uint64_t steps = fast1->stats().steps + fast2->stats().steps;
      EXPECT_GT(steps, fast_steps) << "tick " << k << ": the max-speed sessions got the rest";
      fast_steps = steps;
    }
  }
  EXPECT_EQ(paced->stats().pacing_resyncs, 0u);
  EXPECT_NEAR(paced->latest()->realtime_factor, 1.0, kDt);
  EXPECT_GT(fast1->stats().steps, 0u);
  EXPECT_GT(fast2->stats().steps, 0u);
  // Both pause (each at the end of its slice in progress, which a move of the clock ends), so
  // that the runners go without waiting for a million seconds of run.
  for (SimRunner* r : {fast1.get(), fast2.get()}) r->submit(Control{Control::Action::pause});
  ASSERT_TRUE(wait_for([&] {
    clock.advance(10ms);
    return !fast1->latest()->running && !fast2->latest()->running;
  }));
}

/// Forty ticks of 20 ms: at each, the paced session reaches the clock's time, and every ten the
/// stepping one has published progress.
void expect_paced_ticks(SimRunner& paced, testing::ManualClock& clock, WallClock::time_point t0, SimRunner& stepping) {
  double seen = 0.0;
  for (int k = 1; k <= 40; ++k) {
    clock.advance(20ms);
    const double target = std::chrono::duration<double>(clock.now() - t0).count();
    ASSERT_TRUE(wait_for([&] { return paced.latest()->t >= target - 1e-9; }))
        << "tick " << k << ": the paced session stays at " << paced.latest()->t << " of " << target;
    if (k % 10 == 0) {
      const double now = stepping.latest()->t;
      EXPECT_GT(now, seen) << "tick " << k << ": the step's progress is published";
      seen = now;
    }
  }
}

// A step command of a billion steps on one session and a paced session at 1x on a single worker:
// the step runs in bursts as long as a max-speed slice, each ended by a move of the clock, so the
// paced session keeps every tick while the step goes on and readers see it progress. Were the
// step one slice, the paced session would miss every tick.
TEST(SimScheduler, ALongStepCommandHoldsTheWorkerNoLongerThanASlice) {
  testing::ManualClock clock;
  SimScheduler s(1, clock);
  Scenario long_run = fixtures::paper_case(1);
  long_run.duration = 1e7;
  auto stepping = runner_on(s, long_run);
  auto paced = runner_on(s);
  std::atomic<bool> answered{false};
  {
    StopWhileTicking stop{*stepping, clock};
    call(*paced, Control{Control::Action::start});
    const auto t0 = clock.now();
    ASSERT_TRUE(stepping->submit(Control{Control::Action::step, 1'000'000'000}, [&](const CommandResult&) { answered = true; }));
    // Its first burst ends when the clock moves: move it until the step has begun.
    ASSERT_TRUE(wait_for([&] {
      clock.advance(1ms);
      return stepping->latest()->steps > 0;
    }));
    ASSERT_NO_FATAL_FAILURE(expect_paced_ticks(*paced, clock, t0, *stepping));
    EXPECT_FALSE(answered) << "a billion steps are not done yet";
    EXPECT_EQ(paced->stats().pacing_resyncs, 0u);
  }
  EXPECT_FALSE(answered) << "a stopped runner's step is dropped, not answered";
}

// What is queued behind a step command waits until the step has taken all its steps, over
// however many slices, and is then applied in its order at the time the step reached.
TEST(SimScheduler, CommandsQueuedAfterALongStepApplyWhenItEnds) {
  testing::ManualClock clock;
  SimScheduler s(1, clock);
  Scenario long_run = fixtures::paper_case(1);
  long_run.duration = 1e4;
  auto r = runner_on(s, long_run);
  StopWhileTicking stop{*r, clock};
  constexpr std::uint64_t kSteps = 1'000'000;
  std::mutex mu;
  std::vector<std::pair<std::string, CommandResult>> answers;
  auto note = [&](std::string what) {
    return [&, what](const CommandResult& res) {
      std::lock_guard lk(mu);
      answers.emplace_back(what, res);
    };
  };
  ASSERT_TRUE(r->submit(Control{Control::Action::step, kSteps}, note("step")));
  ASSERT_TRUE(r->submit(stuck_motor_6_now(), note("fault")));
  ASSERT_TRUE(r->submit(Control{Control::Action::step, 1}, note("one")));
  bool progress = false;
  ASSERT_TRUE(wait_for([&] {
    clock.advance(1ms);
    const auto snap = r->latest();
    progress |= snap->steps > 0 && snap->steps < kSteps;
    std::lock_guard lk(mu);
    return answers.size() == 3;
  }, 120s));
  EXPECT_TRUE(progress) << "the step was published on its way";
  ASSERT_EQ(answers[0].first, "step");
  ASSERT_EQ(answers[1].first, "fault");
  ASSERT_EQ(answers[2].first, "one");
  for (const auto& [what, res] : answers) EXPECT_TRUE(res.ok) << what << ": " << res.error.message;
  EXPECT_EQ(answers[0].second.t, 0.0) << "a command's time is when it was applied";
  EXPECT_NEAR(answers[1].second.t, kSteps * kDt, 1e-6) << "the fault waited for the whole step";
  EXPECT_EQ(r->latest()->steps, kSteps + 1);
  // The log has the step's own event after what the run met on the way, then the fault's.
  const std::vector<RunnerEvent> events = r->events_since(0);
  const auto stepped = std::find_if(events.begin(), events.end(), [](const RunnerEvent& e) { return e.kind == "control" && e.steps == kSteps; });
  ASSERT_NE(stepped, events.end());
  EXPECT_NEAR(stepped->t, kSteps * kDt, 1e-6);
  for (auto e = events.begin(); e != stepped; ++e) EXPECT_LE(e->t, stepped->t) << e->kind;
  EXPECT_TRUE(std::any_of(stepped, events.end(), [](const RunnerEvent& e) { return e.kind == "fault_start"; }));
}

// A paused session has no slices until a command wakes it, and then one at once, on the worker
// that a paced session at 1000x shares.
TEST(SimScheduler, ACommandWakesAPausedSession) {
  testing::ManualClock clock;
  SimScheduler s(1, clock);
  auto busy = runner_on(s), idle = runner_on(s);
  call(*busy, Speed{1000, false});
  call(*busy, Control{Control::Action::start});
  for (int i = 1; i <= 20; ++i) {
    const CommandResult r = call(*idle, Control{Control::Action::step, 10});
    EXPECT_TRUE(r.ok);
    EXPECT_NEAR(idle->latest()->t, 10 * i * kDt, 1e-12);
    clock.advance(1ms);
  }
  EXPECT_EQ(idle->stats().steps, 200u);
  EXPECT_TRUE(wait_for([&] { return busy->stats().steps > 0; })) << "the paced session steps on the same worker";
}

// stop() while a slice of the runner runs (held in a command's completion, which runs in the
// slice) waits for the slice to end; the worker never touches the runner afterwards (ASan and
// TSan see the destroyed runner), and the pool goes on stepping the others.
TEST(SimScheduler, StopWaitsForTheSliceInProgress) {
  SimScheduler s(1);
  auto other = runner_on(s);
  auto r = runner_on(s);
  std::promise<void> in_slice, release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<bool> stop_returned{false};
  std::atomic<int> seen_stop_returned{-1};
  ASSERT_TRUE(r->submit(Control{Control::Action::step, 1}, [&, released](const CommandResult&) {
    in_slice.set_value();
    released.wait();
    seen_stop_returned = stop_returned.load() ? 1 : 0;
  }));
  in_slice.get_future().wait();
  std::thread stopper([&] {
    r->stop();
    stop_returned = true;
  });
  // Once a submit is refused, stop() has begun.
  ASSERT_TRUE(wait_for([&] { return !r->submit(Control{Control::Action::pause}); }));
  release.set_value();
  stopper.join();
  EXPECT_EQ(seen_stop_returned.load(), 0) << "stop() returned while the slice still ran";
  r.reset();
  EXPECT_TRUE(call(*other, Control{Control::Action::step, 5}).ok);
  EXPECT_EQ(other->latest()->steps, 5u);
}

// Runners are created and destroyed on four threads while others run paced and at max speed on
// the same two workers; every command answered before a stop is answered once, none after.
TEST(SimScheduler, RunnersComeAndGoWhileOthersStep) {
  SimScheduler s(2);
  auto fast = runner_on(s), paced = runner_on(s);
  call(*fast, Speed{1, true});
  call(*fast, Control{Control::Action::start});
  call(*paced, Speed{10, false});
  call(*paced, Control{Control::Action::start});
  std::atomic<int> answered{0}, accepted{0};
  std::vector<std::thread> makers;
  for (int m = 0; m < 4; ++m)
    makers.emplace_back([&, m] {
      for (int i = 0; i < 15; ++i) {
        auto r = runner_on(s);
        if ((i + m) % 3 == 0) {
          call(*r, Speed{1, true});
          call(*r, Control{Control::Action::start});
        } else if ((i + m) % 3 == 1) {
          call(*r, Control{Control::Action::start});
        }
        const CommandResult res = call(*r, Control{Control::Action::step, 3});
        EXPECT_TRUE(res.ok);
        // Left queued or in flight as the runner goes: answered or dropped, never after the runner.
        for (int k = 0; k < 3; ++k) accepted += r->submit(Control{Control::Action::pause}, [&](const CommandResult&) { ++answered; });
        if (i % 2) r->stop();
        r.reset();
      }
    });
  for (std::thread& t : makers) t.join();
  EXPECT_LE(answered.load(), accepted.load());
  EXPECT_TRUE(fast->latest()->running);
  EXPECT_GT(fast->stats().steps, 0u);
  EXPECT_TRUE(call(*paced, Control{Control::Action::pause}).ok);
  EXPECT_GT(paced->latest()->t, 0.0);
}

}  // namespace
}  // namespace hstsim::runtime
