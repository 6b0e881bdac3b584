// Controllers side by side in the live runner: the runs of a comparison stepped in lockstep,
// each bit for bit what it is alone, live commands reaching every run they apply to, and a
// session export that replays every run.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/core/gain_rules.hpp"
#include "engine/runtime/headless_run.hpp"
#include "engine/runtime/sim_runner.hpp"
#include "paper_cases.hpp"
#include "runner_test_support.hpp"

namespace hstsim::runtime {
namespace {

Scenario with_kind(Scenario sc, ControllerKind kind) {
  sc.controller.kind = kind;
  return sc;
}

/// Paper case 2 (piecewise modes, a stuck motor) with the adaptive law, the fixed-gain law and
/// the PID side by side.
LoadScenario three_controllers(double duration) {
  Scenario base = fixtures::paper_case(2);
  base.duration = duration;
  return {base,
          {{"adaptive", base},
           {"fixed_gain", with_kind(base, ControllerKind::fixed_gain)},
           {"pid", with_kind(base, ControllerKind::pid)}}};
}

/// Every history row of `live` equals, to the bit, the state of `alone` stepped on its own to
/// the row's time (V2 aside: a bare Simulation has none). Returns the rows compared.
std::size_t expect_history_is_the_run_alone(const HistoryColumns& live, const Scenario& alone, const std::string& name) {
  Simulation sim(alone);
  LightSample s;
  for (std::size_t i = 0; i < live.size(); ++i) {
    const double t = live.c[LightSample::t][i];
    while (sim.time() < t - 1e-9) sim.step();
    EXPECT_TRUE(same_bits(sim.time(), t)) << name << ": " << sim.time() << " vs " << t;
    sim.light_sample(s);
    for (int k = 0; k < LightSample::channels(live.xi); ++k) {
      if (k == LightSample::v2) continue;
      if (!same_bits(s.c[k], live.c[k][i])) {
        ADD_FAILURE() << name << ": " << LightSample::name(k) << " at t = " << t << ": " << s.c[k] << " alone vs "
                      << live.c[k][i] << " compared";
        return i;
      }
    }
  }
  return live.size();
}

/// The same columns to the bit (NaN included: a channel a run does not fill is NaN in both).
bool same_columns(const HistoryColumns& a, const HistoryColumns& b) {
  if (a.xi != b.xi || a.envelope != b.envelope || a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.c.size(); ++k) {
    if (a.c[k].size() != b.c[k].size()) return false;
    for (std::size_t i = 0; i < a.c[k].size(); ++i)
      if (!same_bits(a.c[k][i], b.c[k][i])) return false;
  }
  return true;
}

void expect_same_metrics(const RunMetrics& a, const RunMetrics& b, const std::string& name) {
  EXPECT_TRUE(same_bits(a.max_abs_e, b.max_abs_e)) << name << ": " << a.max_abs_e << " vs " << b.max_abs_e;
  EXPECT_TRUE(same_bits(a.rms_e, b.rms_e)) << name << ": " << a.rms_e << " vs " << b.rms_e;
  EXPECT_TRUE(same_bits(a.max_abs_e_after_100s, b.max_abs_e_after_100s)) << name;
  EXPECT_TRUE(same_bits(a.final_abs_e, b.final_abs_e)) << name;
  EXPECT_TRUE(same_bits(a.max_abs_ev, b.max_abs_ev)) << name;
  EXPECT_TRUE(same_bits(a.max_abs_F, b.max_abs_F)) << name << ": " << a.max_abs_F << " vs " << b.max_abs_F;
  EXPECT_TRUE(same_bits(a.chattering_hz, b.chattering_hz)) << name;
  EXPECT_TRUE(same_bits(a.saturated_s, b.saturated_s)) << name;
  EXPECT_EQ(a.steps, b.steps) << name;
}

TEST(SimRunnerCompare, EachRunIsBitForBitTheRunAloneAndItsMetricsThoseOfHstsimRun) {
  const LoadScenario load = three_controllers(150.0);
  SimRunner r(fixtures::paper_case(1));
  ASSERT_TRUE(call(r, load).ok);
  EXPECT_EQ(r.run_names(), (std::vector<std::string>{"adaptive", "fixed_gain", "pid"}));
  ASSERT_TRUE(call(r, Control{Control::Action::step, 10'000'000}).ok);  // to the end
  const auto snap = r.latest();
  ASSERT_EQ(snap->runs.size(), 3u);
  EXPECT_EQ(snap->t, 150.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const CompareRun& run = load.compare[i];
    const RunView& view = snap->runs[i];
    EXPECT_EQ(view.name, run.name);
    EXPECT_EQ(view.controller.kind, run.scenario.controller.kind);
    EXPECT_EQ(view.status.state, RunState::finished) << run.name;
    const HistoryColumns h = r.history(i, 0.0, 1e9, 1u << 30);
    EXPECT_EQ(h.size(), 15001u) << run.name;
    // histories() reads every run at once: each is its run's history, under its name.
    const std::vector<SimRunner::RunHistory> all = r.histories(0.0, 1e9, 1u << 30).runs;
    ASSERT_EQ(all.size(), 3u);
    EXPECT_EQ(all[i].name, run.name);
    EXPECT_TRUE(same_columns(all[i].columns, h)) << run.name;
    EXPECT_EQ(expect_history_is_the_run_alone(h, run.scenario, run.name), h.size());
    expect_same_metrics(view.metrics, run_headless(run.scenario, [](const Simulation&) {}).metrics, run.name);
  }
  // The primary's fields are the first run's.
  EXPECT_EQ(snap->sample.p.e, snap->runs[0].sample.p.e);
  EXPECT_EQ(snap->controller, snap->runs[0].controller);
  // The three runs really differ (a comparison of identical runs would prove nothing).
  EXPECT_NE(snap->runs[0].metrics.rms_e, snap->runs[1].metrics.rms_e);
  EXPECT_NE(snap->runs[0].metrics.rms_e, snap->runs[2].metrics.rms_e);
}

TEST(SimRunnerCompare, WithoutAComparisonTheOneRunIsRunZeroAndNothingElseChanges) {
  SimRunner r(fixtures::paper_case(2));
  call(r, Control{Control::Action::step, 500});
  const auto snap = r.latest();
  ASSERT_EQ(snap->runs.size(), 1u) << "one run is a session of one run";
  EXPECT_EQ(snap->runs[0].name, "");
  EXPECT_EQ(snap->runs[0].steps, snap->steps);
  EXPECT_EQ(snap->runs[0].status.state, snap->status.state);
  EXPECT_TRUE(same_bits(snap->runs[0].sample.p.e, snap->sample.p.e));
  EXPECT_GT(snap->runs[0].metrics.rms_e, 0.0);
  EXPECT_TRUE(r.run_names().empty());
  const std::vector<SimRunner::RunHistory> all = r.histories(0.0, 1e9, 1000).runs;
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].name, "");
  EXPECT_TRUE(same_columns(all[0].columns, r.history(0.0, 1e9, 1000)));
  const StreamBatch b = r.take_stream();
  EXPECT_TRUE(b.runs.empty());
  EXPECT_TRUE(b.run_names.empty());
  EXPECT_EQ(b.samples.size(), 51u);
  EXPECT_TRUE(r.export_recorded_session().compare.empty());
}

// A fault, its repair and a gain update, live, in the middle of a comparison: every run takes
// the fault; each takes only the gains its law reads; the export replays every run to the bit.
TEST(SimRunnerCompare, LiveCommandsReachEveryRunTheyApplyToAndTheExportReplaysEachRun) {
  SimRunner r(fixtures::paper_case(1));
  ASSERT_TRUE(call(r, three_controllers(300.0)).ok);
  call(r, Control{Control::Action::step, 8123});
  const CommandResult injected = call(r, stuck_motor_6_now());
  ASSERT_TRUE(injected.ok) << injected.error.message;
  call(r, Control{Control::Action::step, 5555});
  GainUpdate g;
  g.r2 = 2.5;          // backstepping: adaptive and fixed_gain
  g.gamma_rho = 3e4;   // adaptive only
  g.kp = 5e5;          // pid only
  g.k1 = 2e-3;         // backstepping
  const std::uint64_t before = r.last_event_seq();
  ASSERT_TRUE(call(r, Command{g}).ok);
  call(r, Control{Control::Action::step, 4000});
  ASSERT_TRUE(call(r, Command{RepairFault{injected.fault_id}}).ok);
  call(r, Control{Control::Action::step, 10'000'000});

  const auto snap = r.latest();
  ASSERT_EQ(snap->runs.size(), 3u);
  const ControllerSpec& adaptive = snap->runs[0].controller;
  const ControllerSpec& fixed = snap->runs[1].controller;
  const ControllerSpec& pid = snap->runs[2].controller;
  EXPECT_EQ(adaptive.r2, 2.5);
  EXPECT_EQ(adaptive.gains.rho, 3e4);
  EXPECT_EQ(adaptive.kp, 4e5) << "the adaptive law does not read kp";
  EXPECT_EQ(fixed.r2, 2.5);
  EXPECT_EQ(fixed.k1, 2e-3);
  EXPECT_NE(fixed.gains.rho, 3e4) << "the fixed-gain law adapts nothing";
  EXPECT_EQ(pid.kp, 5e5);
  EXPECT_EQ(pid.r2, 2.0) << "the PID does not read r2";
  for (const RunView& v : snap->runs) EXPECT_EQ(v.status.state, RunState::finished) << v.name;

  // One gains event per run that took a part, naming it; the fault once, for all.
  int gains_events = 0, injections = 0;
  for (const RunnerEvent& e : r.events_since(before)) {
    if (e.kind == "gains") {
      ++gains_events;
      EXPECT_FALSE(e.run.empty());
    }
  }
  for (const RunnerEvent& e : r.events_since(0))
    if (e.kind == "fault_injected") {
      ++injections;
      EXPECT_TRUE(e.run.empty());
    }
  EXPECT_EQ(gains_events, 3);
  EXPECT_EQ(injections, 1);

  const SimRunner::RecordedSession session = r.export_recorded_session();
  ASSERT_EQ(session.compare.size(), 3u);
  EXPECT_EQ(session.t, 300.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const CompareRun& run = session.compare[i];
    ASSERT_EQ(run.scenario.schedule.size(), 3u) << run.name;
    const HistoryColumns h = r.history(i, 0.0, 1e9, 1u << 30);
    EXPECT_EQ(expect_history_is_the_run_alone(h, run.scenario, run.name), h.size());
    // The replay's own metrics are the live ones: commands are counted at their instant as the
    // replay counts them.
    expect_same_metrics(snap->runs[i].metrics, run_headless(run.scenario, [](const Simulation&) {}).metrics, run.name);
  }
}

TEST(SimRunnerCompare, AGainUpdateNoComparedLawReadsIsRefusedNamingTheGain) {
  Scenario base = fixtures::paper_case(2);
  SimRunner r(base);
  ASSERT_TRUE(call(r, LoadScenario{base, {{"fixed_gain", with_kind(base, ControllerKind::fixed_gain)},
                                          {"pid", with_kind(base, ControllerKind::pid)}}})
                  .ok);
  call(r, Control{Control::Action::step, 100});
  GainUpdate g;
  g.gamma_rho = 3e4;
  const CommandResult res = call(r, Command{g});
  ASSERT_FALSE(res.ok);
  EXPECT_EQ(res.error.path, "gamma_rho");
  EXPECT_NE(res.error.message.find("none of the compared controllers"), std::string::npos) << res.error.message;
  EXPECT_TRUE(r.export_session().schedule.empty());
  // A range error is the range error, whoever reads the gain.
  GainUpdate bad;
  bad.kp = -1;
  const CommandResult neg = call(r, Command{bad});
  ASSERT_FALSE(neg.ok);
  EXPECT_EQ(neg.error.path, "kp");
  EXPECT_EQ(r.latest()->runs[1].controller.kp, 4e5);
}

// A run that diverges stops where it diverged; the others go on to the end. Its rows in the
// stream are NaN from then on, at the same times as the others'.
TEST(SimRunnerCompare, ARunThatDivergesStopsAndTheOthersGoOn) {
  LoadScenario load = three_controllers(120.0);
  // A PID too weak to follow: its error grows past a limit the other two stay within.
  const double limit = 5.0;  // m
  ControllerSpec& weak = load.compare[2].scenario.controller;
  weak.kp = 10.0;
  weak.ki = 0.0;
  weak.kd = 10.0;
  load.compare[2].name = "weak_pid";
  load.scenario.limits.max_abs_e = limit;
  for (CompareRun& c : load.compare) {
    const double worst = run_headless(c.scenario, [](const Simulation&) {}).metrics.max_abs_e;
    if (c.name == "weak_pid") {
      ASSERT_GT(worst, limit);
    } else {
      ASSERT_LT(worst, limit) << c.name;
    }
    c.scenario.limits.max_abs_e = limit;
  }
  const std::size_t bad = 2;

  SimRunner r(fixtures::paper_case(1));
  ASSERT_TRUE(call(r, load).ok);
  r.take_stream();
  call(r, Control{Control::Action::step, 10'000'000});
  const auto snap = r.latest();
  EXPECT_EQ(snap->t, 120.0);
  const double diverged_at = snap->runs[bad].status.t;
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(snap->runs[i].status.state, i == bad ? RunState::diverged : RunState::finished) << load.compare[i].name;
  ASSERT_LT(diverged_at, 120.0);
  // Its history ends with the last record at or before it diverged (records are 0.01 s apart).
  const double last = r.history(bad, 0.0, 1e9, 1u << 30).c[LightSample::t].back();
  EXPECT_LE(last, diverged_at);
  EXPECT_GT(last, diverged_at - 0.01);

  bool told = false;
  for (const RunnerEvent& e : r.events_since(0))
    if (e.kind == "diverged") {
      EXPECT_EQ(e.run, load.compare[bad].name);
      told = true;
    }
  EXPECT_TRUE(told);

  // The stream: every run row for row at the primary's times.
  StreamBatch b;
  {
    RunnerOptions o;
    o.stream_max_samples = 1u << 20;  // unthinned, to check every row
    SimRunner unthinned(fixtures::paper_case(1), o);
    ASSERT_TRUE(call(unthinned, load).ok);
    unthinned.take_stream();
    call(unthinned, Control{Control::Action::step, 10'000'000});
    b = unthinned.take_stream();
  }
  ASSERT_EQ(b.runs.size(), 2u);
  EXPECT_EQ(b.run_names, (std::vector<std::string>{"fixed_gain", "weak_pid"}));
  std::size_t nan_rows = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(b.runs[k].size(), b.samples.size());
    for (std::size_t i = 0; i < b.samples.size(); ++i) {
      const double t = b.samples[i].c[LightSample::t];
      ASSERT_EQ(b.runs[k][i].c[LightSample::t], t);
      const std::vector<LightSample>& lane = b.runs[k];
      if (k + 1 == bad && t > diverged_at) {
        EXPECT_TRUE(std::isnan(lane[i].c[LightSample::e])) << "t = " << t;
        ++nan_rows;
      } else {
        EXPECT_FALSE(std::isnan(lane[i].c[LightSample::e])) << "t = " << t;
      }
    }
  }
  EXPECT_GT(nan_rows, 1000u);
  // A finished comparison cannot start again.
  const CommandResult start = call(r, Control{Control::Action::start});
  EXPECT_FALSE(start.ok);
}

// Thinned batches keep each run's peaks: the largest |e| of every run in a long stretch is in
// the batch, at the same row for all.
TEST(SimRunnerCompare, ThinnedBatchesKeepEveryRunsPeaks) {
  RunnerOptions o;
  o.stream_max_samples = 16;
  SimRunner r(fixtures::paper_case(1), o);
  ASSERT_TRUE(call(r, three_controllers(60.0)).ok);
  r.take_stream();
  call(r, Control{Control::Action::step, 2000});
  const StreamBatch b = r.take_stream();
  ASSERT_EQ(b.runs.size(), 2u);
  EXPECT_LE(b.samples.size(), 16u * 3);
  EXPECT_GT(b.skipped, 0u);
  for (std::size_t k = 0; k < 2; ++k) {
    const HistoryColumns h = r.history(k + 1, 0.0, 1e9, 1u << 30);
    double peak = -kInf;
    for (std::size_t i = 1; i < h.size(); ++i) peak = std::max(peak, h.c[LightSample::e][i]);
    double kept = -kInf;
    for (const LightSample& s : b.runs[k]) kept = std::max(kept, s.c[LightSample::e]);
    EXPECT_EQ(kept, peak) << b.run_names[k];
    double low = kInf, kept_low = kInf;
    for (std::size_t i = 1; i < h.size(); ++i) low = std::min(low, h.c[LightSample::e][i]);
    for (const LightSample& s : b.runs[k]) kept_low = std::min(kept_low, s.c[LightSample::e]);
    EXPECT_EQ(kept_low, low) << b.run_names[k];
  }
}

}  // namespace
}  // namespace hstsim::runtime
