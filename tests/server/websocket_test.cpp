// /ws over real sockets: the hello and history a late joiner gets, batches at about 30 Hz,
// commands with ack and error answers and their effect in the stream, refusals, and a slow
// client that must not slow anyone else down.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <thread>

#include "manual_clock.hpp"
#include "server/codec/api_codec.hpp"
#include "server_fixture.hpp"
#include "tests/lib/columns_read.hpp"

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

// The stream's rate and contents are checked exactly against a synthetic clock in
// stream_broadcaster_test.cpp; over a real socket, what a client gets and in what order.
TEST_F(WebSocket, HelloHistoryThenTheStream) {
  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 5000}}).status, 200);
  WsClient c(port_);
  ASSERT_TRUE(c.connected());
  const json hello = json::parse(*c.recv());
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_NEAR(hello["state"]["t"].get<double>(), 5.0, 1e-9);
  EXPECT_EQ(hello["epoch"], 1) << "the session's first load";
  EXPECT_EQ(hello["state"]["epoch"], 1);
  const json history = json::parse(*c.recv());
  EXPECT_EQ(history["type"], "history");
  EXPECT_EQ(history["epoch"], 1);
  ASSERT_EQ(history["runs"].size(), 1u) << "one run: a session of one run";
  EXPECT_EQ(history["runs"][0]["name"], "");
  EXPECT_EQ(history["runs"][0]["t"].size(), 501u);  // 100 Hz over the first 5 s
  EXPECT_EQ(history["runs"][0]["t"].back(), 5.0);

  ASSERT_EQ(post("/api/speed", {{"factor", 10}}).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  int batches = 0;
  std::uint64_t last_seq = 0;
  double last_t = 0.0;  // the first batch may repeat samples the history already had
  while (batches < 20) {
    auto m = c.recv(10s);  // patience, not a rate
    ASSERT_TRUE(m) << "after " << batches << " batches";
    const json j = json::parse(*m);
    if (j["type"] != "samples") continue;
    ++batches;
    for (const char* k : {"skipped", "wall", "epoch", "state", "runs"}) ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["epoch"], 1);
    ASSERT_EQ(j["runs"].size(), 1u);
    const json& run = j["runs"][0];
    for (const char* k : {"name", "status", "metrics", "t", "e", "ev", "x", "xm", "v", "vm", "F", "nu0", "healthy", "healthy_est"})
      ASSERT_TRUE(run.contains(k)) << k;
    EXPECT_GT(j["seq"].get<std::uint64_t>(), last_seq);
    last_seq = j["seq"];
    if (!run["t"].empty()) {
      EXPECT_GE(run["t"][0].get<double>(), last_t);
      last_t = run["t"].back();
    }
    EXPECT_TRUE(j["state"]["running"].get<bool>() || batches < 3);
  }
  EXPECT_GT(last_t, 5.0) << "the batches carry the run forward";
}

// Clients that connect between two publications share one serialization of the history (the
// server's SnapshotMemo); what they get is the history of the snapshot their hello shows, and a
// client after the next publication gets the newer one, not the shared old text.
TEST_F(WebSocket, ClientsOfOneSnapshotShareItsHistoryAndLaterOnesGetTheirOwn) {
  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 3000}}).status, 200);
  const auto snap = runner_->latest();
  const std::string expected = codec::history_message(runner_->histories(snap->t - 600.0, snap->t, 6000));
  std::vector<std::string> histories;
  for (int i = 0; i < 3; ++i) {
    WsClient c(port_);
    ASSERT_TRUE(c.connected());
    EXPECT_NEAR(json::parse(*c.recv())["state"]["t"].get<double>(), 3.0, 1e-9);
    histories.push_back(*c.recv());
  }
  for (const std::string& h : histories) EXPECT_EQ(h, expected);

  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 1000}}).status, 200);
  WsClient late(port_);
  ASSERT_TRUE(late.connected());
  EXPECT_NEAR(json::parse(*late.recv())["state"]["t"].get<double>(), 4.0, 1e-9);
  const json h = json::parse(*late.recv())["runs"][0];
  EXPECT_EQ(h["t"].size(), 401u);  // 100 Hz over the first 4 s
  EXPECT_EQ(h["t"].back(), 4.0);
}

// The compact encoding (server/INTERFACES.md, "Compact encoding"): asked for by subprotocol, it
// carries what the JSON stream carries, the history in parts, the batches under the same seq;
// t exact, the rest to float32 (the JSON has 7 significant digits: both within 1e-6).
namespace compact {

const std::map<std::string, std::string> kOffer = {{"Sec-WebSocket-Protocol", "hstsim.binary.v1"}};

/// Every run's columns of a JSON message ("runs": [{..., "t": [...], ...}]) against the binary
/// frame's "K.t", ... of the same message.
void expect_same_columns(const json& js, const testing_columns::Frame& bin, const std::string& what) {
  std::size_t columns = 0;
  for (std::size_t k = 0; k < js["runs"].size(); ++k)
    for (const auto& [ch, values] : js["runs"][k].items()) {
      if (!values.is_array()) continue;
      const std::string name = std::to_string(k) + "." + ch;
      ASSERT_TRUE(bin.cols.count(name)) << what << ": column " << name << " missing from the binary frame";
      const std::vector<double>& col = bin.cols.at(name);
      ++columns;
      ASSERT_EQ(values.size(), col.size()) << what << ": " << name;
      for (std::size_t i = 0; i < col.size(); ++i) {
        if (values[i].is_null()) {
          EXPECT_TRUE(std::isnan(col[i])) << what << ": " << name << "[" << i << "]";
        } else if (ch == "t") {
          EXPECT_EQ(col[i], values[i].get<double>()) << what << ": " << name << "[" << i << "]";
        } else {
          EXPECT_NEAR(col[i], values[i].get<double>(), 1e-6 * std::abs(col[i]) + 1e-300) << what << ": " << name << "[" << i << "]";
        }
      }
    }
  EXPECT_EQ(columns, bin.cols.size()) << what << ": the binary frame has columns the JSON message has not";
}

/// The history's parts, read in order from `c` (binary frames only), joined. The live batches
/// that come between the parts (INTERFACES.md: the history comes behind them) go to `between`.
testing_columns::Frame read_history(WsClient& c, std::vector<testing_columns::Frame>& between) {
  testing_columns::Frame whole;
  for (std::size_t part = 0;;) {
    auto m = c.recv(10s);
    if (!m) throw std::runtime_error("no history part " + std::to_string(part));
    // Nothing happens between the hello and the last part (the run is paused, nobody sends a
    // command), so no event may come in between: the server leaves out of a client's stream the
    // events its hello counted, such as the step before connecting when the broadcaster's next
    // tick finds this client already registered
    // (StreamBroadcasterTest.AClientGetsNoEventItsHelloCountedOnlyTheOnesAfter). That tick's
    // batch does come, ahead of the parts still queued.
    if (!c.last_binary()) throw std::runtime_error("a text frame inside the history: " + m->substr(0, 80));
    auto f = testing_columns::read_frame(*m);
    if (f.header["type"] == "samples") {
      between.push_back(std::move(f));
      continue;
    }
    if (f.header["type"] != "history" || f.header["part"] != part) throw std::runtime_error("not part " + std::to_string(part));
    for (auto& [name, col] : f.cols) whole.cols[name].insert(whole.cols[name].end(), col.begin(), col.end());
    whole.header = f.header;
    if (++part == f.header["parts"].get<std::size_t>()) return whole;
  }
}

}  // namespace compact

TEST_F(WebSocket, CompactEncodingIsNegotiatedAndCarriesWhatTheJsonStreamCarries) {
  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 5000}}).status, 200);
  WsClient js(port_);
  WsClient bin(port_, "/ws", compact::kOffer);
  ASSERT_TRUE(js.connected() && bin.connected());
  EXPECT_EQ(js.subprotocol(), "");
  EXPECT_EQ(bin.subprotocol(), "hstsim.binary.v1");

  const json hello = json::parse(*bin.recv());
  EXPECT_FALSE(bin.last_binary()) << "the hello stays JSON text";
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_NEAR(hello["state"]["t"].get<double>(), 5.0, 1e-9);
  std::vector<testing_columns::Frame> between;
  const auto history = compact::read_history(bin, between);
  EXPECT_EQ(history.header["parts"], 2) << "501 points in parts of 256";
  EXPECT_EQ(history.header["epoch"], hello["epoch"]);
  ASSERT_EQ(history.cols.at("0.t").size(), 501u);
  EXPECT_EQ(history.cols.at("0.t").back(), 5.0);
  // A batch between the parts can only be the step's, taken by a tick after this client joined:
  // paused, nothing newer than the history exists.
  for (const auto& f : between)
    for (double t : f.cols.at("0.t")) EXPECT_LE(t, 5.0) << "a batch between the history's parts";
  ASSERT_EQ(json::parse(*js.recv())["type"], "hello");
  const json js_history = json::parse(*js.recv());
  ASSERT_EQ(js_history["type"], "history");
  EXPECT_FALSE(js.last_binary());
  compact::expect_same_columns(js_history, history, "history");

  ASSERT_EQ(post("/api/speed", {{"factor", 10}}).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  std::map<std::uint64_t, json> js_batches;
  std::map<std::uint64_t, testing_columns::Frame> bin_batches;
  const auto end = Clock::now() + 20s;  // patience, not a rate
  while ((js_batches.size() < 10 || bin_batches.size() < 10) && Clock::now() < end) {
    if (js_batches.size() < 10)
      if (auto m = js.recv(10s)) {
        EXPECT_FALSE(js.last_binary());
        json j = json::parse(*m);
        if (j["type"] == "samples") {
          const auto seq = j.at("seq").get<std::uint64_t>();
          js_batches[seq] = std::move(j);
        }
      }
    if (bin_batches.size() < 10)
      if (auto m = bin.recv(10s)) {
        if (!bin.last_binary()) {
          EXPECT_NE(json::parse(*m)["type"], "samples") << "a text batch on the compact stream";
          continue;
        }
        auto f = testing_columns::read_frame(*m);
        ASSERT_EQ(f.header["type"], "samples");
        const auto seq = f.header.at("seq").get<std::uint64_t>();
        bin_batches[seq] = std::move(f);
      }
  }
  int common = 0;
  for (const auto& [seq, f] : bin_batches) {
    auto it = js_batches.find(seq);
    if (it == js_batches.end()) continue;
    ++common;
    for (const char* k : {"skipped", "wall", "epoch", "state"}) EXPECT_EQ(f.header[k], it->second[k]) << "seq " << seq << ": " << k;
    compact::expect_same_columns(it->second, f, "seq " + std::to_string(seq));
  }
  EXPECT_GE(common, 5) << "the two clients saw the same batches";
}

TEST_F(WebSocket, SubprotocolsChooseTheStreamFoxgloveFirst) {
  WsClient unknown(port_, "/ws", {{"Sec-WebSocket-Protocol", "chat.v2"}});
  ASSERT_TRUE(unknown.connected());
  EXPECT_EQ(unknown.subprotocol(), "");
  (void)unknown.recv();  // hello
  (void)unknown.recv();
  EXPECT_FALSE(unknown.last_binary()) << "an unknown subprotocol gets the JSON stream";

  WsClient both(port_, "/ws", {{"Sec-WebSocket-Protocol", "hstsim.binary.v1, foxglove.sdk.v1"}});
  ASSERT_TRUE(both.connected());
  EXPECT_EQ(both.subprotocol(), "foxglove.sdk.v1");

  WsClient wrong_path(port_, "/foxglove", compact::kOffer);
  EXPECT_FALSE(wrong_path.connected());
  EXPECT_EQ(wrong_path.refusal_status(), 400);
}

// A client that is not reading yet when it connects (a page still busy, a congested link): its
// history waits behind the live batches, which are written first as they come, and the history
// still arrives whole and in order.
TEST_F(WebSocket, CompactHistoryGoesBehindTheLiveBatches) {
  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 60000}}).status, 200);  // 600 s: 24 parts
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  WsClient c(port_, "/ws", compact::kOffer, 4096);
  ASSERT_TRUE(c.connected());
  std::this_thread::sleep_for(500ms);  // batches come meanwhile; the history fills the socket
  ASSERT_EQ(json::parse(*c.recv())["type"], "hello");
  std::size_t next_part = 0, parts = 0, points = 0, batches_before_last_part = 0;
  const auto end = Clock::now() + 30s;
  while ((parts == 0 || next_part < parts) && Clock::now() < end) {
    auto m = c.recv(10s);
    ASSERT_TRUE(m);
    if (!c.last_binary()) continue;  // events
    const auto f = testing_columns::read_frame(*m);
    if (f.header["type"] == "samples") {
      ++batches_before_last_part;
      continue;
    }
    ASSERT_EQ(f.header["type"], "history");
    ASSERT_EQ(f.header["part"], next_part) << "parts in order, none lost";
    parts = f.header["parts"];
    points += f.cols.at("0.t").size();
    ++next_part;
  }
  ASSERT_EQ(next_part, parts);
  EXPECT_EQ(parts, 24u);
  EXPECT_EQ(points, 6000u);
  EXPECT_GT(batches_before_last_part, 0u) << "the live batches did not get ahead of the history";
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
  const json effect = until(c, [](const json& j) { return j["type"] == "samples" && !j["runs"][0]["healthy"].empty() && j["runs"][0]["healthy"].back() == 15.0; });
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

// The client writes the whole 2 MiB before it reads anything, as a simple synchronous client
// does: the server must let it finish (reading and dropping the rest) so that the 1009 it sent is
// still there to be read, instead of resetting the link under the client's write.
void expect_oversize_closes_with_1009(int port, const std::string& target,
                                      const std::map<std::string, std::string>& headers = {}) {
  WsClient c(port, target, headers);
  ASSERT_TRUE(c.connected());
  c.send(std::string(2 << 20, ' '));
  // The run streams at 30 Hz while the 2 MiB go out (slowly under a sanitizer on a loaded
  // machine): read every batch sent before the close frame, however many, until the link ends.
  const auto end = Clock::now() + 20s;
  while (Clock::now() < end && c.recv(5s)) {
  }
  EXPECT_FALSE(c.connected());
  EXPECT_EQ(c.close_code(), 1009);
}

TEST_F(WebSocket, OversizeMessageClosesWith1009) { expect_oversize_closes_with_1009(port_, "/ws"); }

TEST_F(WebSocket, OversizeMessageClosesWith1009OnFoxglove) {
  expect_oversize_closes_with_1009(port_, "/foxglove", {{"Sec-WebSocket-Protocol", "foxglove.websocket.v1"}});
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
// The runner runs on a synthetic clock that the test moves in 20 ms steps at 50x: after each
// step it must stand exactly where the clock says (a stalled runner never gets there; one that
// ran ahead is caught too), however loaded the machine is; the machine's load only stretches how
// long the test takes. The reader's own rate while the stuck client is held is checked in
// Resilience.StuckReaderIsCutWhileOthersKeepReceiving.
class WebSocketOnAClock : public WebSocket {
 protected:
  void SetUp() override {
    ServerFixture::SetUp();
    runtime::RunnerOptions ro;
    ro.clock = &clock_;
    start(options(), nullptr, "paper-case2", ro);
  }
  runtime::testing::ManualClock clock_;
};

TEST_F(WebSocketOnAClock, StuckClientDoesNotStallOthersOrTheRunner) {
  constexpr double kSpeed = 50;
  json long_run = get_json("/api/scenario");
  long_run["duration"] = 1e7;
  ASSERT_EQ(post("/api/scenario", long_run).status, 200);
  ASSERT_EQ(post("/api/speed", {{"factor", kSpeed}}).status, 200);
  WsClient reader(port_);
  ASSERT_TRUE(reader.connected());
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  WsClient stuck(port_, "/ws", {}, 4096);
  ASSERT_TRUE(stuck.connected());
  const double dropped0 = metric("hstsim_ws_batches_dropped_total");
  // The reader reads on a thread of its own, all the time.
  std::atomic<int> batches{0};
  std::atomic<bool> reading{true}, finished{false};
  std::thread reading_thread([&] {
    while (reading) {
      auto m = reader.recv(20s);  // patience, not a rate
      if (!m) break;
      if (m->find("\"type\":\"samples\"") != std::string::npos) ++batches;
    }
    finished = true;
  });
  const double t0 = runner_->latest()->t;
  bool dropped = false;
  // 3 s of the runner's clock, and on until the stuck client's writes block (its batches then
  // replace each other).
  for (int i = 1; i <= 150 || (!dropped && i <= 3000); ++i) {
    if (i % 50 == 0) dropped = metric("hstsim_ws_batches_dropped_total") > dropped0;
    clock_.advance(20ms);
    const double target = t0 + kSpeed * 0.02 * i;
    const auto end = Clock::now() + 20s;
    while (runner_->latest()->t < target - 1e-9 && Clock::now() < end) std::this_thread::sleep_for(1ms);
    ASSERT_GE(runner_->latest()->t, target - 1e-9) << "step " << i << ": the runner stalled";
    ASSERT_LT(runner_->latest()->t, target + 1e-3 + 1e-9) << "step " << i << ": the runner ran ahead of its clock";
  }
  EXPECT_EQ(runner_->stats().pacing_resyncs, 0u);
  EXPECT_TRUE(dropped) << "the stuck client's batches are replaced, not queued";
  // The reader kept reading: with the run moving on, its batches keep coming (patience, not a
  // rate), while the stuck client is still connected.
  const int so_far = batches;
  const auto end = Clock::now() + 20s;
  while (batches < so_far + 3 && Clock::now() < end) {
    clock_.advance(20ms);
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_GE(batches, so_far + 3) << "the reader got no more batches after " << so_far;
  EXPECT_GT(so_far, 0);
  EXPECT_EQ(metric("hstsim_ws_clients"), 2.0) << "the stuck client is held, not yet cut";
  reading = false;
  while (!finished) {  // the next message wakes the reading thread; the run moving on sends one
    clock_.advance(20ms);
    std::this_thread::sleep_for(5ms);
  }
  reading_thread.join();
}

// hstsim_ws_tick_delivery_seconds is the time to a tick's LAST client: while one client is stuck,
// each tick waits for it until a newer one replaces it in its queue, which is at least
// ws_stream_depth (4) ticks of 33 ms later, however fast the reader is. The tick schedule never
// runs faster than its period, so "over 0.1 s" is a bound of the structure, not a timing.
TEST_F(WebSocket, TickDeliveryWaitsForTheLastClient) {
  const char* kDelivered = "hstsim_ws_tick_delivery_seconds_count";
  // The count of deliveries within 0.1 s, whatever digits the exposition prints the bound with.
  auto fast_count = [this] {
    const std::string body = request(port_, "GET", "/metrics").body, head = "hstsim_ws_tick_delivery_seconds_bucket{le=\"";
    for (auto pos = body.find("\n" + head); pos != std::string::npos; pos = body.find("\n" + head, pos + 1)) {
      const std::size_t le = pos + 1 + head.size();
      if (std::abs(std::stod(body.substr(le)) - 0.1) < 1e-9) return std::stod(body.substr(body.find("} ", le) + 2));
    }
    ADD_FAILURE() << "no bucket le=0.1";
    return -1.0;
  };
  json long_run = get_json("/api/scenario");
  long_run["duration"] = 1e7;
  ASSERT_EQ(post("/api/scenario", long_run).status, 200);
  ASSERT_EQ(post("/api/speed", {{"factor", 50}}).status, 200);
  WsClient reader(port_);
  ASSERT_TRUE(reader.connected());
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  for (int batches = 0; batches < 3;) {
    auto m = reader.recv(10s);  // patience, not a rate
    ASSERT_TRUE(m);
    if (m->find("\"type\":\"samples\"") != std::string::npos) ++batches;
  }
  EXPECT_GE(metric(kDelivered), 1.0) << "the reader's batches were delivered";
  EXPECT_GE(metric("hstsim_ws_tick_interval_seconds_count"), 2.0);
  WsClient stuck(port_, "/ws", {}, 4096);
  ASSERT_TRUE(stuck.connected());
  std::atomic<bool> reading{true};
  std::thread reading_thread([&] {
    while (reading && reader.recv(20s)) {
    }
  });
  const double dropped0 = metric("hstsim_ws_batches_dropped_total");
  const auto end = Clock::now() + 20s;  // patience
  while (metric("hstsim_ws_batches_dropped_total") == dropped0 && Clock::now() < end) std::this_thread::sleep_for(10ms);
  ASSERT_GT(metric("hstsim_ws_batches_dropped_total"), dropped0) << "the stuck client never blocked";
  const double delivered0 = metric(kDelivered), fast0 = fast_count();
  while (metric(kDelivered) < delivered0 + 10 && Clock::now() < end) std::this_thread::sleep_for(10ms);
  const double delivered = metric(kDelivered) - delivered0, fast = fast_count() - fast0;
  EXPECT_GE(delivered, 10.0) << "the ticks the stuck client dropped count as delivered";
  EXPECT_EQ(fast, 0.0) << "a tick reported before its stuck client let go of it";
  EXPECT_EQ(metric("hstsim_ws_clients"), 2.0) << "the stuck client was held throughout";
  reading = false;
  reading_thread.join();
}

// Every load is a new epoch (server/INTERFACES.md "Epochs"): a client that follows the stream
// through a load sees the epoch move on once, with the new load's runs, and never back.
TEST_F(WebSocket, ALoadMovesTheEpochOnInTheStreamAndNeverBack) {
  WsClient c(port_);
  ASSERT_TRUE(c.connected());
  const json hello = json::parse(*c.recv());
  const auto first = hello["epoch"].get<std::uint64_t>();
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  ASSERT_FALSE(until(c, [&](const json& j) { return j["type"] == "samples" && j["epoch"] == first; }).is_null());
  ASSERT_EQ(post("/api/scenario", {{"preset", "paper-case2"}, {"compare", {"adaptive", "pid"}}}).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  std::uint64_t newest = first;
  int after = 0;
  const auto end = Clock::now() + 20s;  // patience, not a rate
  while (after < 10 && Clock::now() < end) {
    const json j = until(c, [](const json& m) { return m["type"] == "samples"; });
    ASSERT_FALSE(j.is_null());
    const auto epoch = j["epoch"].get<std::uint64_t>();
    ASSERT_GE(epoch, newest) << "a batch of an older load after one of a newer";
    newest = epoch;
    if (epoch == first) {
      ASSERT_EQ(j["runs"].size(), 1u) << "the old load's one run";
      continue;
    }
    EXPECT_EQ(epoch, first + 1) << "one load, one epoch";
    ASSERT_EQ(j["runs"].size(), 2u);
    EXPECT_EQ(j["runs"][1]["name"], "pid");
    ++after;
  }
  EXPECT_EQ(after, 10);
  EXPECT_EQ(get_json("/api/state")["epoch"], first + 1);
  EXPECT_EQ(get_json("/api/trace?runs=all")["epoch"], first + 1);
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
