// The session's stepping on its own, stepped by hand: no thread, no clock. A session of one run
// is the run alone; a comparison's runs go in lockstep; a command reaches every run that goes on
// and the log, a refused one neither; a load starts a new epoch; and the recording (a
// SessionRecorder watching the stepper) holds what the runs reached, of the load it names.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/runtime/session_recorder.hpp"
#include "engine/runtime/session_stepper.hpp"
#include "paper_cases.hpp"
#include "runner_test_support.hpp"

namespace hstsim::runtime {
namespace {

/// Counts what the stepper tells, and checks that each point is told once, in time order.
class CountingObserver final : public StepObserver {
 public:
  void on_start(SessionStepper& s) override {
    ++starts;
    last_t.assign(s.size(), -1.0);
    points.assign(s.size(), 0);
    rounds = 0;
  }
  void on_point(SessionStepper& s, std::size_t k) override {
    EXPECT_GT(s.sim(k).time(), last_t[k]) << "run " << k << " told a point twice or backwards";
    last_t[k] = s.sim(k).time();
    ++points[k];
  }
  void on_round(SessionStepper&, std::size_t) override { ++rounds; }
  void on_command(SessionStepper&, const ScheduledCommand& c) override { commands.push_back(c); }

  int starts = 0;
  std::vector<double> last_t;
  std::vector<std::size_t> points;
  std::size_t rounds = 0;
  std::vector<ScheduledCommand> commands;
};

LoadScenario case2_compared(double duration) {
  Scenario base = fixtures::paper_case(2);
  base.duration = duration;
  Scenario fixed = base;
  fixed.controller.kind = ControllerKind::fixed_gain;
  return {base, {{"adaptive", base}, {"fixed_gain", fixed}}};
}

TEST(SessionStepper, OneRunIsTheRunAloneStepForStep) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 5.0;
  CountingObserver seen;
  SessionStepper s(describe_session({sc, {}}, 1), &seen);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(seen.starts, 1);
  EXPECT_EQ(s.info()->name(0), "") << "a session of one run: its run has no name";
  Simulation alone(sc);
  while (!s.all_done()) {
    s.step_round();
    alone.step();
    ASSERT_TRUE(same_bits(s.sim(0).time(), alone.time()));
    ASSERT_TRUE(same_bits(s.sim(0).point().x, alone.point().x)) << "at t = " << alone.time();
    ASSERT_TRUE(same_bits(s.sim(0).point().F, alone.point().F)) << "at t = " << alone.time();
  }
  EXPECT_TRUE(alone.done());
  EXPECT_EQ(seen.points[0], alone.steps());
  EXPECT_EQ(seen.rounds, alone.steps()) << "one run: a round is a step";
  const std::vector<RunView> views = s.run_views();
  ASSERT_EQ(views.size(), 1u) << "one run is a session of one run";
  EXPECT_EQ(views[0].name, "");
  EXPECT_EQ(views[0].steps, alone.steps());
  EXPECT_EQ(views[0].status.state, alone.status().state);
}

TEST(SessionStepper, AComparisonGoesInLockstepAndACommandReachesEveryRun) {
  CountingObserver seen;
  SessionStepper s(describe_session(case2_compared(20.0), 1), &seen);
  ASSERT_EQ(s.size(), 2u);
  for (int i = 0; i < 300; ++i) s.step_round();
  EXPECT_TRUE(same_bits(s.sim(0).time(), s.sim(1).time()));
  EXPECT_EQ(seen.rounds, 300u);

  int id = 0;
  Command stuck = stuck_motor_6_now();
  ASSERT_FALSE(s.apply(stuck, id).has_value());
  EXPECT_GT(id, 0);
  ASSERT_EQ(s.log().size(), 1u);
  EXPECT_TRUE(same_bits(s.log()[0].at, s.time())) << "a fault without a start starts now, and is logged then";
  ASSERT_EQ(seen.commands.size(), 1u);
  for (std::size_t k = 0; k < s.size(); ++k) {
    ASSERT_FALSE(s.sim(k).faults().empty()) << "run " << k;
    EXPECT_EQ(s.sim(k).faults().back().id, id) << "the same id in every run";
  }

  // A gain no compared law reads is refused whole: nothing logged, nothing told.
  GainUpdate none;
  none.kp = 1.0;
  Command update = none;
  const std::optional<Error> refused = s.apply(update, id);
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->path, "kp");
  EXPECT_EQ(s.log().size(), 1u);
  EXPECT_EQ(seen.commands.size(), 1u);

  // What the log holds replays: run 1 alone with the session's schedule is where it stands.
  const RecordedSession replay = record_session(s.info(), s.log(), s.time());
  ASSERT_EQ(replay.compare.size(), 2u);
  Simulation alone(replay.compare[1].scenario);
  for (int i = 0; i < 200; ++i) s.step_round();
  while (alone.time() < s.sim(1).time() - 1e-9) alone.step();
  EXPECT_TRUE(same_bits(alone.point().x, s.sim(1).point().x));
  EXPECT_TRUE(same_bits(alone.point().F, s.sim(1).point().F));
}

TEST(SessionStepper, SharedEventsAreToldOnceAndARunsOwnUnderItsName) {
  SessionStepper s(describe_session(case2_compared(700.0), 1), nullptr);  // past the first fault (600 s)
  std::vector<RunnerEvent> events;
  s.take_events(events);
  events.clear();
  while (!s.all_done()) s.step_round();
  s.take_events(events);
  std::size_t mode_changes = 0, finished = 0, fault_starts = 0;
  for (const RunnerEvent& e : events) {
    if (e.kind == "fault_start") {
      ++fault_starts;
      EXPECT_EQ(e.run, "") << "a fault is every run's";
    }
    if (e.kind == "mode") {
      ++mode_changes;
      EXPECT_EQ(e.run, "") << "a mode by time is every run's";
    }
    if (e.kind == "finished") {
      ++finished;
      EXPECT_TRUE(e.run == "adaptive" || e.run == "fixed_gain") << e.run;
    }
  }
  EXPECT_GT(mode_changes, 0u);
  EXPECT_EQ(fault_starts, 1u) << "told once, not once per run";
  EXPECT_EQ(finished, 2u) << "each run tells its own end";
  events.clear();
  s.take_events(events);
  EXPECT_TRUE(events.empty()) << "taken once";
}

TEST(SessionStepper, ALoadStartsAnewAndTheRecordingNamesItsEpoch) {
  SessionRecorder rec(HistoryStore::Options{});
  SessionStepper s(describe_session(case2_compared(20.0), 1), &rec);
  for (int i = 0; i < 500; ++i) s.step_round();
  int id = 0;
  Command stuck = stuck_motor_6_now();
  ASSERT_FALSE(s.apply(stuck, id).has_value());
  rec.flush();
  SessionHistories h = rec.histories(0.0, 1e9, 1u << 20);
  ASSERT_EQ(h.session->epoch, 1u);
  ASSERT_EQ(h.runs.size(), 2u);
  EXPECT_EQ(h.runs[1].name, "fixed_gain");
  EXPECT_TRUE(same_bits(h.runs[0].columns.c[LightSample::t].back(), s.sim(0).time()))
      << "the command's instant is recorded (with the command's effect)";
  EXPECT_EQ(rec.recorded_session().scenario.schedule.size(), fixtures::paper_case(2).schedule.size() + 1);

  Scenario lone = fixtures::paper_case(1);
  s.load(describe_session({lone, {}}, 2));
  EXPECT_TRUE(s.log().empty());
  h = rec.histories(0.0, 1e9, 1u << 20);
  EXPECT_EQ(h.session->epoch, 2u);
  ASSERT_EQ(h.runs.size(), 1u);
  EXPECT_EQ(h.runs[0].columns.size(), 1u) << "the new load's initial point only";
  const RunHistoryRead gone = rec.history(std::optional<std::string_view>("fixed_gain"), 0.0, 1e9, 100);
  EXPECT_FALSE(gone.run.has_value()) << "a run of the old load is not found in the new one";
  EXPECT_EQ(gone.session->epoch, 2u);
  const StreamBatch b = rec.take_stream(64);
  EXPECT_EQ(b.session->epoch, 2u);
  EXPECT_TRUE(b.runs.empty());
  EXPECT_EQ(rec.recorded_session().scenario.schedule, lone.schedule) << "the log went with the load";
}

}  // namespace
}  // namespace hstsim::runtime
