// /ws over real sockets: the hello and history a late joiner gets, batches at about 30 Hz,
// commands with ack and error answers and their effect in the stream, refusals, and a slow
// client that must not slow anyone else down.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

class WebSocket : public ServerFixture {
 protected:
  void SetUp() override {
    ServerFixture::SetUp();
    start();
  }

  /// Reads messages until one satisfies `pred` (returned) or the time is up (null).
  template <class Pred>
  static json until(WsClient& c, Pred&& pred, std::chrono::milliseconds limit = 5s) {
    const auto end = Clock::now() + limit;
    while (Clock::now() < end) {
      auto m = c.recv(std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()) + 1ms);
      if (!m) return nullptr;
      json j = json::parse(*m, nullptr, false);
      if (pred(j)) return j;
    }
    return nullptr;
  }
};

TEST_F(WebSocket, HelloHistoryThenBatchesAtAbout30Hz) {
  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 5000}}).status, 200);
  WsClient c(port_);
  ASSERT_TRUE(c.connected());
  const json hello = json::parse(*c.recv());
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_NEAR(hello["state"]["t"].get<double>(), 5.0, 1e-9);
  const json history = json::parse(*c.recv());
  EXPECT_EQ(history["type"], "history");
  EXPECT_EQ(history["t"].size(), 501u);  // 100 Hz over the first 5 s
  EXPECT_EQ(history["t"].back(), 5.0);

  ASSERT_EQ(post("/api/speed", {{"factor", 10}}).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  int batches = 0;
  std::size_t samples = 0;
  double last_t = 0;
  const auto t0 = Clock::now();
  while (Clock::now() - t0 < 2s) {
    auto m = c.recv(1s);
    ASSERT_TRUE(m);
    const json j = json::parse(*m);
    if (j["type"] != "samples") continue;
    ++batches;
    samples += j["t"].size();
    for (const char* k : {"t", "e", "ev", "x", "xm", "v", "vm", "F", "nu0", "healthy", "healthy_est"}) ASSERT_TRUE(j.contains(k)) << k;
    if (!j["t"].empty()) {
      EXPECT_GE(j["t"][0].get<double>(), last_t);
      last_t = j["t"].back();
    }
    EXPECT_TRUE(j["state"]["running"].get<bool>() || batches < 3);
  }
  // About 30 Hz whatever the speed; 10x at 100 Hz history is ~1000 samples per second.
  EXPECT_GE(batches, 45);
  EXPECT_LE(batches, 75);
  EXPECT_GT(samples, 1500u);
}

TEST_F(WebSocket, FaultCommandIsAckedAndShowsInTheStream) {
  WsClient c(port_);
  ASSERT_TRUE(c.connected());
  ASSERT_EQ(post("/api/speed", {{"factor", 20}}).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  const double est0 = get_json("/api/state")["estimates"]["healthy_est"];
  c.send(R"({"type":"command","id":"c8","op":"fault","motor":3,"force":[{"const":2e5}]})");
  const json ack = until(c, [](const json& j) { return j["type"] == "ack" || j["type"] == "error"; });
  ASSERT_EQ(ack["type"], "ack") << ack.dump();
  EXPECT_EQ(ack["id"], "c8");
  EXPECT_EQ(ack["fault_id"], 4);
  const json started = until(c, [](const json& j) { return j["type"] == "event" && j["kind"] == "fault_start"; });
  ASSERT_FALSE(started.is_null());
  EXPECT_EQ(started["id"], 4);
  const json effect = until(c, [](const json& j) { return j["type"] == "samples" && !j["healthy"].empty() && j["healthy"].back() == 15.0; });
  ASSERT_FALSE(effect.is_null()) << "the stream should show 15 healthy motors";
  EXPECT_EQ(get_json("/api/state")["sample"]["healthy"], 15.0);
  // The adaptation sees it: 1/rho_knu_h sits at its initial 20 (case 2 starts at 80 % of the
  // truth) until the failure, then leaves it toward the new truth, 15 (slowly, and not
  // monotonically: 0.2 to 0.8 closer 150 s later, depending on when the fault landed).
  EXPECT_EQ(est0, 20.0);
  ASSERT_EQ(post("/api/control", {{"action", "pause"}}).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 150000}}).status, 200);
  const double est1 = get_json("/api/state")["estimates"]["healthy_est"];
  EXPECT_LT(est1, est0 - 0.1) << est0 << " -> " << est1;
  EXPECT_GT(est1, 15.0);
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);

  c.send(R"({"type":"command","id":7,"op":"gains","r2":2.5})");
  const json gack = until(c, [](const json& j) { return j["type"] == "ack" && j["id"] == 7; });
  ASSERT_FALSE(gack.is_null());
  EXPECT_EQ(gack["gains"]["r2"], 2.5);
  EXPECT_EQ(get_json("/api/gains")["r2"], 2.5);
}

TEST_F(WebSocket, BadMessagesGetErrorAnswersAndChangeNothing) {
  WsClient c(port_);
  ASSERT_TRUE(c.connected());
  const json before = fingerprint();
  struct Case {
    const char* message;
    const char* field;
    const char* kind = "invalid";
  };
  const Case cases[] = {
      {"{not json", ""},
      {R"([1,2,3])", ""},
      {R"({"type":"hello"})", "type"},
      {R"({"type":"command","id":"a"})", "op"},
      {R"({"type":"command","id":"b","op":"launch"})", "op"},
      {R"({"type":"command","id":"c","op":"gains","r2":-1})", "r2"},
      {R"({"type":"command","id":"d","op":"gains"})", ""},
      {R"({"type":"command","id":"e","op":"speed","factor":5000})", "factor"},
      {R"({"type":"command","id":"f","op":"control","action":"jump"})", "action"},
      {R"({"type":"command","id":"g","op":"fault","motor":40})", "motor"},
      {R"({"type":"command","id":"h","op":"repair","id2":1})", "fault_id"},
      {R"({"type":"command","id":"i","op":"repair","fault_id":99})", "id", "not_found"},
      {R"({"type":"command","id":{"x":1},"op":"control","action":"start"})", "id"},
  };
  for (const Case& k : cases) {
    c.send(k.message);
    const json e = until(c, [](const json& j) { return j["type"] == "error"; });
    ASSERT_FALSE(e.is_null()) << k.message;
    EXPECT_EQ(e["error"]["field"], k.field) << k.message << " -> " << e.dump();
    EXPECT_EQ(e["error"]["kind"], k.kind) << k.message << " -> " << e.dump();
  }
  c.send_binary("\x01\x02");
  EXPECT_FALSE(until(c, [](const json& j) { return j["type"] == "error"; }).is_null());
  EXPECT_EQ(fingerprint(), before);
}

TEST_F(WebSocket, OversizeMessageClosesWith1009) {
  WsClient c(port_);
  ASSERT_TRUE(c.connected());
  c.send(std::string(2 << 20, ' '));
  for (int i = 0; i < 10 && c.recv(2s); ++i) {
  }
  EXPECT_EQ(c.close_code(), 1009);
}

TEST_F(WebSocket, ForeignOriginOrHostIsRefused) {
  WsClient evil(port_, "/ws", {{"Origin", "http://evil.example"}});
  EXPECT_FALSE(evil.connected());
  EXPECT_EQ(evil.refusal_status(), 403);
  WsClient own(port_, "/ws", {{"Origin", "http://127.0.0.1:" + std::to_string(port_)}});
  EXPECT_TRUE(own.connected());
  WsClient bad_host(port_, "/ws", {{"Host", "rebind.example:" + std::to_string(port_)}});
  EXPECT_FALSE(bad_host.connected());
  EXPECT_EQ(bad_host.refusal_status(), 403);
}

// A client that stops reading (with a small receive buffer, so the server's writes really
// block) must not slow the runner or the other clients; it loses batches and is cut.
//
// The runner is paced (not at max speed) so that "keeps its speed" has a meaning that does not
// depend on how much CPU the machine has to spare: at max speed the step rate moves with every
// other process on the machine (in CI, a parallel test under TSan), and comparing two such rates
// measured seconds apart tested the machine, not the server. A stall shows here as the runner
// falling behind its clock: the pacer then re-anchors and counts a resync, and the simulated
// time falls short of speed x wall time.
TEST_F(WebSocket, StuckClientDoesNotStallOthersOrTheRunner) {
  constexpr double kSpeed = 50;  // 50k steps/s: a few times below what even a TSan build manages
  json long_run = get_json("/api/scenario");
  long_run["duration"] = 1e7;
  ASSERT_EQ(post("/api/scenario", long_run).status, 200);
  ASSERT_EQ(post("/api/speed", {{"factor", kSpeed}}).status, 200);
  WsClient reader(port_);
  ASSERT_TRUE(reader.connected());
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  struct Phase {
    double sim_seconds, wall_seconds, batches_per_s, resyncs;
  };
  // The runner's progress and the reader's batches over `span`, reading all the while.
  auto measure = [&](std::chrono::milliseconds span) {
    const double t0_sim = get_json("/api/state")["t"];
    const double resyncs0 = metric("hstsim_pacing_resyncs_total");
    int batches = 0;
    const auto t0 = Clock::now();
    while (Clock::now() - t0 < span) {
      auto m = reader.recv(1s);
      EXPECT_TRUE(m) << "the reading client stopped receiving";
      if (!m) break;
      if (m->find("\"type\":\"samples\"") != std::string::npos) ++batches;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double sim = get_json("/api/state")["t"].get<double>() - t0_sim;
    return Phase{sim, wall, batches / wall, metric("hstsim_pacing_resyncs_total") - resyncs0};
  };
  const Phase alone = measure(1500ms);
  WsClient stuck(port_, "/ws", {}, 4096);
  ASSERT_TRUE(stuck.connected());
  const double dropped0 = metric("hstsim_ws_batches_dropped_total");
  const Phase with_stuck = measure(3000ms);
  RecordProperty("sim_s_per_wall_s", std::to_string(alone.sim_seconds / alone.wall_seconds) + " -> " +
                                         std::to_string(with_stuck.sim_seconds / with_stuck.wall_seconds));
  EXPECT_EQ(with_stuck.resyncs, 0) << "the runner never fell 250 ms behind its clock";
  // Without a resync the lag stays under 250 ms of wall time at both ends of the phase.
  EXPECT_GT(with_stuck.sim_seconds, kSpeed * (with_stuck.wall_seconds - 0.3)) << "the runner keeps its speed";
  EXPECT_LT(with_stuck.sim_seconds, kSpeed * (with_stuck.wall_seconds + 0.3)) << "and does not run ahead of it";
  EXPECT_GT(with_stuck.batches_per_s, 0.7 * alone.batches_per_s) << "the reader keeps its rate";
  EXPECT_GT(with_stuck.batches_per_s, 20.0) << "about 30 batches per second for the client that reads";
  EXPECT_GT(metric("hstsim_ws_batches_dropped_total") - dropped0, 10.0)
      << "the stuck client's batches are replaced, not queued";
}

TEST_F(WebSocket, ManyClientsAllReceive) {
  std::vector<std::unique_ptr<WsClient>> clients;
  for (int i = 0; i < 40; ++i) {
    clients.push_back(std::make_unique<WsClient>(port_));
    ASSERT_TRUE(clients.back()->connected()) << i;
  }
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  for (auto& c : clients) {
    const json j = until(*c, [](const json& m) { return m["type"] == "samples"; });
    EXPECT_FALSE(j.is_null());
  }
  EXPECT_EQ(get_json("/api/state")["running"], true);
}

}  // namespace
}  // namespace hstsim::testing_client
