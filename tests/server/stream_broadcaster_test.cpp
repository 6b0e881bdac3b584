// The 30 Hz stream against a synthetic clock, with a runner on the same clock: ticks one period
// apart whatever they cost, one batch per tick whatever the speed, every sample delivered at low
// speeds, thinned keeping the peaks at high ones, nothing sent when nothing changed, events once.
// Exact counts, whatever the machine's load (its real-time behaviour is in tests/bench/ws_load).

#include "server/http/stream_broadcaster.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <nlohmann/json.hpp>
#include <thread>

#include "manual_clock.hpp"
#include "server/codec/api_codec.hpp"
#include "server/codec/foxglove_codec.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/http/dashboard_protocol.hpp"
#include "server/http/tick_schedule.hpp"

namespace hstsim::http {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using runtime::Control;
using runtime::Speed;

class StreamBroadcasterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    runtime::RunnerOptions o;
    o.clock = &clock_;
    runner_ = std::make_unique<runtime::SimRunner>(codec::load_scenario("paper-case2"), o);
  }

  void call(runtime::RunnerCommand c) {
    std::promise<void> p;
    auto f = p.get_future();
    ASSERT_TRUE(runner_->submit(std::move(c), [&](const runtime::CommandResult&) { p.set_value(); }));
    ASSERT_EQ(f.wait_for(20s), std::future_status::ready);
  }
  /// A constant 100 kN fault on `motor`, from now.
  void inject_fault(int motor) {
    FaultSpec f;
    f.motor = motor;
    f.from = runtime::kNow;
    f.force = constant_signal(1e5);
    call(Command{InjectFault{f}});
  }

  /// Moves the clock to the next tick, waits (real time, patience only) until the runner shows
  /// `target` (s simulated), and ticks for one listener.
  Broadcast tick_at_next(StreamBroadcaster& b, double target) {
    clock_.set(ticks_.next());
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (runner_->latest()->t < target - 1e-9 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(1ms);
    EXPECT_GE(runner_->latest()->t, target - 1e-9) << "the runner did not follow its clock";
    return b.tick(1, 0.0);
  }

  runtime::testing::ManualClock clock_;
  TickSchedule ticks_{clock_, 30.0};  // the server's one schedule for every session's ticks
  std::unique_ptr<runtime::SimRunner> runner_;
};

const runtime::WallClock::duration kPeriod = std::chrono::duration_cast<runtime::WallClock::duration>(std::chrono::duration<double>(1.0 / 30));

TEST_F(StreamBroadcasterTest, TicksAreOnePeriodApartWhateverATickCosts) {
  const auto t0 = clock_.now();
  runtime::WallClock::time_point due{};
  for (int k = 1; k <= 60; ++k) {
    due = ticks_.next();
    ASSERT_EQ(due, t0 + k * kPeriod) << k;
    clock_.set(due + 10ms);  // each tick takes 10 ms: the rate holds
  }
  EXPECT_NEAR(std::chrono::duration<double>(due - t0).count(), 2.0, 1e-6) << "60 ticks in 2 s: 30 Hz";
  // More than a period late (the server was starved): the next tick is now, not a burst of
  // the missed ones.
  clock_.advance(1s);
  EXPECT_EQ(ticks_.next(), clock_.now());
  EXPECT_EQ(ticks_.next(), clock_.now() + kPeriod);
}

TEST_F(StreamBroadcasterTest, AtTenTimesEveryTickSendsOneBatchWithEverySample) {
  call(Speed{10, false});
  call(Control{Control::Action::start});
  StreamBroadcaster b(*runner_);
  std::uint64_t seq = 0;
  double last_t = -0.01;
  std::size_t samples = 0;
  for (int k = 1; k <= 60; ++k) {
    const Broadcast out = tick_at_next(b, 10.0 * std::chrono::duration<double>(k * kPeriod).count());
    ASSERT_TRUE(out.batch) << "tick " << k;
    const json j = json::parse(*out.batch);
    EXPECT_EQ(j["type"], "samples");
    EXPECT_EQ(j["seq"].get<std::uint64_t>(), ++seq) << "numbered as sent";
    EXPECT_EQ(j["skipped"], 0) << "at 10x a third of a second of samples fits a batch";
    EXPECT_TRUE(j["state"]["running"].get<bool>());
    const auto& t = j["runs"][0]["t"];
    ASSERT_FALSE(t.empty()) << "tick " << k;
    EXPECT_LE(t.size(), 64u);
    // Contiguous at the history's 100 Hz: nothing lost, nothing sent twice.
    for (const auto& v : t) {
      ASSERT_NEAR(v.get<double>(), last_t + 0.01, 1e-9) << "tick " << k;
      last_t = v.get<double>();
    }
    samples += t.size();
    // The same samples for Foxglove, one message each, stamped with their simulated time.
    ASSERT_EQ(out.samples.size(), t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      EXPECT_EQ(json::parse(out.samples[i].json)["t"], t[i]);
      EXPECT_EQ(out.samples[i].log_time_ns, static_cast<std::uint64_t>(std::llround(t[i].get<double>() * 1e9)));
    }
  }
  EXPECT_NEAR(last_t, runner_->latest()->t, 0.01);
  EXPECT_EQ(samples, runner_->history(0.0, 1e9, 1u << 20).size()) << "every sample recorded was sent";
  EXPECT_EQ(samples, 2001u) << "20 s at 100 Hz and the initial sample";
}

TEST_F(StreamBroadcasterTest, AtFiveHundredTimesStillOneBatchPerTickThinnedKeepingThePeaks) {
  call(Speed{500, false});
  call(Control{Control::Action::start});
  StreamBroadcaster b(*runner_);
  double prev_t = -1.0;
  for (int k = 1; k <= 30; ++k) {  // 500 s: inside the history's raw 10 minutes
    const Broadcast out = tick_at_next(b, 500.0 * std::chrono::duration<double>(k * kPeriod).count());
    ASSERT_TRUE(out.batch) << "tick " << k;
    const json j = json::parse(*out.batch);
    const double now = runner_->latest()->t;
    const runtime::HistoryColumns h = runner_->history(std::nextafter(prev_t, 1e9), now, 1u << 20);
    ASSERT_FALSE(h.envelope);
    EXPECT_EQ(j["runs"][0]["t"].size(), 64u) << "tick " << k;
    EXPECT_EQ(j["runs"][0]["t"].size() + j["skipped"].get<std::size_t>(), h.size()) << "what is not sent is counted as skipped";
    const auto& e = h.c[LightSample::e];
    std::vector<double> sent;
    for (const auto& v : j["runs"][0]["e"]) sent.push_back(v.get<double>());
    // Sent with 7 significant digits: the peaks to that precision.
    const double lo = *std::min_element(e.begin(), e.end()), hi = *std::max_element(e.begin(), e.end());
    EXPECT_NEAR(*std::min_element(sent.begin(), sent.end()), lo, 1e-6 * std::abs(lo)) << "tick " << k;
    EXPECT_NEAR(*std::max_element(sent.begin(), sent.end()), hi, 1e-6 * std::abs(hi)) << "tick " << k;
    prev_t = now;
  }
}

TEST_F(StreamBroadcasterTest, NothingNewNothingSentAndEventsOnce) {
  StreamBroadcaster b(*runner_);
  const Broadcast first = tick_at_next(b, 0.0);
  ASSERT_TRUE(first.batch) << "the run as loaded";
  EXPECT_FALSE(tick_at_next(b, 0.0).batch) << "paused, nothing changed";
  EXPECT_FALSE(tick_at_next(b, 0.0).batch);
  inject_fault(4);
  const Broadcast after = tick_at_next(b, 0.0);
  ASSERT_TRUE(after.batch) << "a command changes the snapshot: the state goes out";
  EXPECT_EQ(json::parse(*after.batch)["state"]["healthy"], 15.0);
  std::vector<std::string> kinds;
  for (const auto& e : after.events) kinds.push_back(json::parse(*e.json)["kind"]);
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "fault_injected"), kinds.end());
  EXPECT_FALSE(after.gains_changed) << "a fault changes no gain";
  const Broadcast again = tick_at_next(b, 0.0);
  EXPECT_FALSE(again.batch);
  EXPECT_TRUE(again.events.empty()) << "each event once";

  GainUpdate g;
  g.r2 = 3.0;
  call(Command{g});
  const Broadcast gained = tick_at_next(b, 0.0);
  ASSERT_TRUE(gained.gains_changed) << "parameter subscribers hear of it";
  EXPECT_EQ(codec::gains_to_json(gained.gains_changed->controller, gained.gains_changed->bounds)["r2"], 3.0);
  EXPECT_FALSE(tick_at_next(b, 0.0).gains_changed) << "once";
}

// A client that registers between an event and the tick that takes it from the runner (the
// server's order: join, hello, and the next tick finds the client listening): its hello counts
// the event in last_event, and the tick still carries it. The client gets it once, as the past
// (GET /api/events), never after its hello, in either encoding (in the compact one, an event
// after the hello is a control frame that goes out before the history's remaining parts).
TEST_F(StreamBroadcasterTest, AClientGetsNoEventItsHelloCountedOnlyTheOnesAfter) {
  StreamBroadcaster b(*runner_);
  ASSERT_TRUE(tick_at_next(b, 0.0).batch);  // the run as loaded, and its events, taken
  const std::uint64_t before = runner_->last_event_seq();
  call(Control{Control::Action::step, 500});  // an event, not yet taken by the broadcaster
  ASSERT_GT(runner_->last_event_seq(), before) << "the step is told as an event";

  SnapshotMemo<FrameList> histories, binary_histories;
  struct Client {
    std::string name;
    std::unique_ptr<DashboardProtocol> protocol;
    std::uint64_t last_event = 0;
  };
  std::vector<std::unique_ptr<Client>> clients;
  for (const StreamEncoding enc : {StreamEncoding::json, StreamEncoding::binary}) {
    auto c = std::make_unique<Client>();
    c->name = enc == StreamEncoding::json ? "json" : "compact";
    c->protocol = std::make_unique<DashboardProtocol>(*runner_, histories, binary_histories, enc);
    WsOutput out;
    c->protocol->open({}, out);
    ASSERT_FALSE(out.control.empty()) << c->name;
    const json hello = json::parse(*out.control.front().data);
    ASSERT_EQ(hello["type"], "hello") << c->name;
    c->last_event = hello["last_event"].get<std::uint64_t>();
    EXPECT_EQ(c->last_event, runner_->last_event_seq()) << c->name << ": the step's event is counted";
    if (enc == StreamEncoding::binary) {
      EXPECT_EQ(out.bulk.size(), 1u) << "the history: 51 points, one part";
    }
    clients.push_back(std::move(c));
  }

  const Broadcast tick = tick_at_next(b, 0.0);
  ASSERT_FALSE(tick.events.empty()) << "the tick carries the step's event (the case under test)";
  for (const BroadcastEvent& e : tick.events) {
    EXPECT_EQ(json::parse(*e.json)["seq"], e.seq);
    EXPECT_LE(e.seq, clients.front()->last_event);
  }
  for (const auto& c : clients) {
    WsOutput out;
    c->protocol->broadcast(tick, out);
    for (const WsFrame& f : out.control)
      ADD_FAILURE() << c->name << ": after a hello with last_event " << c->last_event << ": " << *f.data;
    EXPECT_EQ(out.stream.size(), 1u) << c->name << ": the batch still goes";
  }

  // What happens after the hello goes to both, once, in order.
  inject_fault(2);
  const Broadcast later = tick_at_next(b, 0.0);
  ASSERT_FALSE(later.events.empty());
  for (const BroadcastEvent& e : later.events) {
    const double t = json::parse(*e.json)["t"].get<double>();
    ASSERT_GT(t, 0.0) << "after the step, so that a missing stamp shows";
    EXPECT_EQ(e.log_time_ns, codec::foxglove::time_ns(t)) << "Foxglove's stamp is the event's t";
  }
  for (const auto& c : clients) {
    WsOutput out;
    c->protocol->broadcast(later, out);
    ASSERT_EQ(out.control.size(), later.events.size()) << c->name;
    std::uint64_t seq = c->last_event;
    for (const WsFrame& e : out.control) {
      const json j = json::parse(*e.data);
      EXPECT_EQ(j["type"], "event") << c->name;
      EXPECT_EQ(j["seq"].get<std::uint64_t>(), ++seq) << c->name << ": every event after the hello, in order";
    }
    EXPECT_EQ(json::parse(*out.control.front().data)["kind"], "fault_injected") << c->name;
  }
}

TEST_F(StreamBroadcasterTest, WithNobodyListeningTheStreamIsDrainedNotHeld) {
  call(Speed{10, false});
  call(Control{Control::Action::start});
  StreamBroadcaster b(*runner_);
  clock_.set(ticks_.next());
  const double target = 10.0 * std::chrono::duration<double>(kPeriod).count();
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (runner_->latest()->t < target - 1e-9 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(1ms);
  const double t1 = runner_->latest()->t;
  EXPECT_FALSE(b.tick(0, 0.0).batch) << "nobody to send to: nothing built";
  const Broadcast next = tick_at_next(b, 2 * target);
  ASSERT_TRUE(next.batch);
  const json j = json::parse(*next.batch);
  EXPECT_GT(j["runs"][0]["t"][0].get<double>(), t1) << "only what came after: the earlier samples were taken";
  EXPECT_EQ(j["seq"], 1) << "numbered as sent";
}

LightSample row_of(const runtime::HistoryColumns& h, std::size_t i) {
  LightSample s;
  for (int k = 0; k < LightSample::kChannels; ++k) s.c[k] = h.c[k].empty() ? std::nan("") : h.c[k][i];
  return s;
}

/// paper-case2 with the adaptive law, the fixed-gain law and the PID side by side (or `kinds`).
runtime::LoadScenario comparison(const std::vector<std::pair<std::string, ControllerKind>>& kinds) {
  const Scenario base = codec::load_scenario("paper-case2");
  runtime::LoadScenario load{base, {}};
  for (const auto& [name, kind] : kinds) {
    Scenario sc = base;
    sc.controller.kind = kind;
    load.compare.push_back({name, sc});
  }
  return load;
}

TEST_F(StreamBroadcasterTest, AComparisonsRunsGoToFoxgloveByNameEachWithItsOwnRows) {
  StreamBroadcaster b(*runner_);
  const Broadcast plain = tick_at_next(b, 0.0);
  ASSERT_TRUE(plain.batch);
  EXPECT_TRUE(plain.runs.empty()) << "without a comparison: no runs";
  EXPECT_TRUE(plain.run_samples.empty());
  EXPECT_EQ(plain.version, runner_->latest()->version);

  call(comparison({{"adaptive", ControllerKind::adaptive}, {"fixed_gain", ControllerKind::fixed_gain}, {"pid", ControllerKind::pid}}));
  call(Control{Control::Action::step, 500});  // 0.5 s at dt = 1 ms: 51 rows at 100 Hz
  const Broadcast out = tick_at_next(b, 0.0);
  ASSERT_TRUE(out.batch);
  EXPECT_EQ(out.runs, (std::vector<std::string>{"adaptive", "fixed_gain", "pid"}));
  EXPECT_EQ(out.version, runner_->latest()->version);
  ASSERT_EQ(out.run_samples.size(), 3u);
  ASSERT_EQ(out.samples.size(), 51u);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::vector<StampedPayload>& rows = out.run_samples[k];
    ASSERT_EQ(rows.size(), out.samples.size()) << out.runs[k] << ": row for row with the samples";
    const runtime::HistoryColumns h = runner_->history(k, 0.0, 1e9, 1u << 20);
    ASSERT_EQ(h.size(), rows.size()) << out.runs[k];
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const json m = json::parse(rows[i].json);
      ASSERT_EQ(m, json::parse(codec::foxglove::run_sample_payload(row_of(h, i)))) << out.runs[k] << " row " << i;
      EXPECT_EQ(m["t"], json::parse(out.samples[i].json)["t"]);
      EXPECT_EQ(rows[i].log_time_ns, out.samples[i].log_time_ns);
      // Each its own run: the laws differ, so do their forces after the first step.
      if (k > 0 && i > 1) {
        EXPECT_NE(m["F"], json::parse(out.run_samples[0][i].json)["F"]) << out.runs[k] << " row " << i;
      }
    }
  }
  EXPECT_EQ(json::parse(out.run_samples[0].back().json)["e"], json::parse(out.samples.back().json)["e"])
      << "the primary's rows are its samples'";

  call(runtime::LoadScenario{codec::load_scenario("paper-case2"), {}});
  const Broadcast back = tick_at_next(b, 0.0);
  EXPECT_TRUE(back.runs.empty()) << "a plain scenario loaded: no runs";
  EXPECT_TRUE(back.run_samples.empty());
  EXPECT_GT(back.version, out.version);
}

TEST_F(StreamBroadcasterTest, ARunThatHasEndedSendsNullsAtTheTimesOfTheOthers) {
  runtime::LoadScenario load = comparison({{"adaptive", ControllerKind::adaptive}, {"weak_pid", ControllerKind::pid}});
  // A PID too weak to follow diverges past 5 m (SimRunnerCompare.ARunThatDivergesStopsAndTheOthersGoOn).
  load.compare[1].scenario.controller.kp = 10.0;
  load.compare[1].scenario.controller.ki = 0.0;
  load.compare[1].scenario.controller.kd = 10.0;
  for (runtime::CompareRun& c : load.compare) {
    c.scenario.duration = 120.0;
    c.scenario.limits.max_abs_e = 5.0;
  }
  load.scenario = load.compare[0].scenario;
  call(load);
  StreamBroadcaster b(*runner_);
  ASSERT_TRUE(tick_at_next(b, 0.0).batch);
  call(Control{Control::Action::step, 10'000'000});  // to the end
  const auto snap = runner_->latest();
  ASSERT_EQ(snap->runs.size(), 2u);
  ASSERT_EQ(snap->runs[1].status.state, RunState::diverged);
  const double diverged_at = snap->runs[1].status.t;
  const Broadcast out = tick_at_next(b, 0.0);
  ASSERT_EQ(out.run_samples.size(), 2u);
  ASSERT_EQ(out.run_samples[1].size(), out.samples.size());
  std::size_t ended = 0;
  for (std::size_t i = 0; i < out.samples.size(); ++i) {
    const json a = json::parse(out.run_samples[0][i].json), w = json::parse(out.run_samples[1][i].json);
    EXPECT_EQ(w["t"], a["t"]) << "row for row";
    EXPECT_TRUE(a["e"].is_number()) << "adaptive goes on to the end";
    if (w["t"].get<double>() > diverged_at) {
      EXPECT_EQ(w, json({{"t", a["t"]}, {"e", nullptr}, {"e_v", nullptr}, {"F", nullptr}}));
      ++ended;
    }
  }
  EXPECT_GT(ended, 0u) << "diverged at " << diverged_at << ", the batch's rows go on to 120 s";
}

}  // namespace
}  // namespace hstsim::http
