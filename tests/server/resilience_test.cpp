// Faults the server must survive: the engine diverging, clients vanishing mid-frame, a flood of
// commands, slow and half-open connections, a stuck reader that must be cut, a failing
// renderer. Each ends with the server still answering everyone else.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <string>
#include <thread>

#include "server/http/api.hpp"
#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

/// A raw TCP connection that sends what it is told and nothing else.
class RawSocket {
 public:
  /// `receive_buffer` > 0: the socket's receive buffer, set before connecting (a small window).
  explicit RawSocket(int port, int receive_buffer = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (receive_buffer > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawSocket() { close(); }
  void send(const std::string& s) { ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL); }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  /// True once the server has closed its side (a read returns 0 or an error); does not wait.
  bool closed_by_peer() {
    char c;
    const ssize_t n = ::recv(fd_, &c, 1, MSG_DONTWAIT);
    return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK);
  }
  bool ok() const { return ok_; }
  /// Reads everything until the peer ends the connection (true) or `patience` runs out (false).
  bool read_to_end(std::string& out, std::chrono::milliseconds patience) {
    const auto end = Clock::now() + patience;
    timeval tv{0, 200000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    char buf[65536];
    while (Clock::now() < end) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n > 0) out.append(buf, static_cast<std::size_t>(n));
      else if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) return true;
    }
    return false;
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};

// No test here bounds a latency or a rate by the wall clock: "served at once" is checked as an
// order of events (answered while the slow connections are still held, while the simulation
// thread is still busy, before the stuck client is cut), which a loaded machine cannot break.
class Resilience : public ServerFixture {
 protected:
  bool state_answered() { return request(port_, "GET", "/api/state").status == 200; }

  /// A server whose WebSocket writes time out after `write_timeout_s`, with a run that outlasts
  /// the test loaded (not started).
  void start_long_run(int write_timeout_s = http::ServerOptions{}.ws_write_timeout_s) {
    http::ServerOptions o = options();
    o.ws_write_timeout_s = write_timeout_s;
    start(o);
    json long_run = get_json("/api/scenario");
    long_run["duration"] = 1e6;
    ASSERT_EQ(post("/api/scenario", long_run).status, 200);
  }

  /// A client that stops reading on `target` (after sending `first`, if any) is cut by the write
  /// timeout while a /ws reader keeps getting batches: the same policy for every protocol.
  void stuck_reader_is_cut(const std::string& target, const std::map<std::string, std::string>& headers,
                           const std::string& first) {
    ASSERT_NO_FATAL_FAILURE(start_long_run(2));
    // Large batches fill a 4 KiB receive window and the server's send buffer within a second.
    WsClient stuck(port_, target, headers, 4096);
    ASSERT_TRUE(stuck.connected());
    if (!first.empty()) stuck.send(first);
    WsClient reader(port_);
    ASSERT_TRUE(reader.connected());
    ASSERT_EQ(post("/api/speed", {{"factor", "max"}}).status, 200);
    ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
    EXPECT_EQ(metric("hstsim_ws_clients"), 2.0);
    const double dropped0 = metric("hstsim_ws_batches_dropped_total");
    auto read_one = [&] {
      auto m = reader.recv(10s);  // patience, not a rate
      EXPECT_TRUE(m) << "the reader stopped receiving";
      return m && m->find("\"type\":\"samples\"") != std::string::npos;
    };
    // Until the stuck client's write blocks: its batches then replace each other.
    const auto end = Clock::now() + 60s;
    while (metric("hstsim_ws_batches_dropped_total") == dropped0 && Clock::now() < end) read_one();
    ASSERT_GT(metric("hstsim_ws_batches_dropped_total"), dropped0) << "the stuck client never blocked";
    // From then until the write timeout cuts it (2 s at least), the reader keeps getting batches.
    int while_stuck = 0;
    while (metric("hstsim_ws_clients") == 2.0 && Clock::now() < end) while_stuck += read_one();
    EXPECT_EQ(metric("hstsim_ws_clients"), 1.0) << "the stuck client was cut by the write timeout";
    EXPECT_GE(while_stuck, 5) << "the reader was starved while the other client was stuck";
  }
};

TEST_F(Resilience, DivergingEngineStopsTheRunNotTheServer) {
  start();
  json sc = get_json("/api/scenario");
  for (const char* g : {"a", "b", "c", "theta", "D"}) sc["controller"]["gains"][g] = 2.0;  // the paper's literal gains
  sc["name"] = "literal-gains";
  ASSERT_EQ(post("/api/scenario", sc).status, 200);
  WsClient ws(port_);
  ASSERT_TRUE(ws.connected());
  ASSERT_EQ(post("/api/speed", {{"factor", "max"}}).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  bool diverged_event = false;
  const auto end = Clock::now() + 10s;
  while (!diverged_event && Clock::now() < end) {
    auto m = ws.recv(2s);
    ASSERT_TRUE(m);
    const json j = json::parse(*m);
    diverged_event = j["type"] == "event" && j["kind"] == "diverged";
  }
  EXPECT_TRUE(diverged_event);
  const json s = get_json("/api/state");
  EXPECT_EQ(s["status"], "diverged");
  EXPECT_FALSE(s["running"].get<bool>());
  EXPECT_GT(s["diverged_at"].get<double>(), 100.0);
  EXPECT_FALSE(s["reason"].get<std::string>().empty());
  // Commands that need a live run are refused with a reason; reset brings it back.
  const Reply again = post("/api/control", {{"action", "start"}});
  EXPECT_EQ(again.status, 409);
  EXPECT_NE(again.body.find("reset"), std::string::npos);
  ASSERT_EQ(post("/api/control", {{"action", "reset"}}).status, 200);
  EXPECT_EQ(get_json("/api/state")["status"], "ok");
}

TEST_F(Resilience, ClientsVanishingMidFrameOrMidRequest) {
  start();
  for (int i = 0; i < 20; ++i) {
    RawSocket http(port_);
    http.send("POST /api/control HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_) +
              "\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{\"act");
    http.close();  // half a body
    RawSocket ws(port_);
    ws.send("GET /ws HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_) +
            "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
            "Sec-WebSocket-Version: 13\r\n\r\n");
    std::this_thread::sleep_for(5ms);
    ws.send(std::string("\x81\xfe\x10\x00\x01\x02", 6));  // a masked text frame header for 4096 bytes, then nothing
    ws.close();
  }
  WsClient fine(port_);
  EXPECT_TRUE(fine.connected());
  EXPECT_EQ(get_json("/api/state")["running"], false);
  EXPECT_TRUE(state_answered());
}

TEST_F(Resilience, CommandFloodIsBoundedAndAnswered) {
  ASSERT_NO_FATAL_FAILURE(start_long_run());
  // Keep the simulation thread busy with one long command, then fill the queue behind it (once
  // the thread has taken the command: what it works on no longer counts against the queue).
  ASSERT_TRUE(runner_->submit(runtime::Control{runtime::Control::Action::step, 20000000}));
  const auto taken = Clock::now() + 20s;  // the long step publishes its progress: then it is being worked on
  while (runner_->latest()->steps == 0 && Clock::now() < taken) std::this_thread::sleep_for(1ms);
  ASSERT_GT(runner_->latest()->steps, 0u);
  int refused = 0;
  for (int i = 0; i < 400; ++i) refused += !runner_->submit(runtime::Speed{1.0 + i % 5, false});
  EXPECT_GE(refused, 400 - 256) << "the queue holds 256 commands";
  const json before = get_json("/api/gains");
  const Reply r = post("/api/gains", {{"r2", 2.7}});
  EXPECT_EQ(r.status, 429) << r.body;
  // Reads are never held up by the queue: answered while the simulation thread still works on
  // the step command (20 M steps, 20000 s of simulated time; seconds at any speed).
  const json busy = get_json("/api/state");
  EXPECT_LT(busy["t"].get<double>(), 20000.0) << "the read waited for the simulation thread";
  // A WebSocket flood: every command gets an answer, applied or refused as queue-full.
  WsClient ws(port_);
  ASSERT_TRUE(ws.connected());
  for (int i = 0; i < 600; ++i) ws.send(R"({"type":"command","id":)" + std::to_string(i) + R"(,"op":"gains","r2":2.2})");
  int acks = 0, full = 0;
  const auto end = Clock::now() + 60s;
  while (acks + full < 600 && Clock::now() < end) {
    auto m = ws.recv(20s);
    if (!m) break;
    const json j = json::parse(*m);
    if (j["type"] == "ack") ++acks;
    if (j["type"] == "error" && j["error"]["message"].get<std::string>().find("queue is full") != std::string::npos) ++full;
  }
  EXPECT_EQ(acks + full, 600) << "every command is answered, applied or refused";
  EXPECT_GT(full, 0);
  EXPECT_TRUE(state_answered());
  // The accepted commands were applied, the refused ones were not.
  EXPECT_EQ(get_json("/api/gains")["r2"], acks > 0 ? 2.2 : before["r2"].get<double>());
}

TEST_F(Resilience, SlowAndHalfOpenConnectionsDoNotBlockOthers) {
  http::ServerOptions o = options();
  o.read_timeout_s = 3;
  start(o);
  std::vector<std::unique_ptr<RawSocket>> slow;
  for (int i = 0; i < 100; ++i) {
    slow.push_back(std::make_unique<RawSocket>(port_));
    ASSERT_TRUE(slow.back()->ok());
    slow.back()->send("GET /api/state HTTP/1.1\r\nHost: 127.0.0.1");  // and never the rest
  }
  std::vector<std::unique_ptr<RawSocket>> idle;  // connected, silent
  for (int i = 0; i < 50; ++i) idle.push_back(std::make_unique<RawSocket>(port_));
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(state_answered());
  WsClient ws(port_);
  EXPECT_TRUE(ws.connected());
  // Others were served while the slow and silent connections were still held: none cut yet
  // (a server that waited on them would have answered only once the read timeout cut them).
  int open = 0;
  for (auto& s : slow) open += !s->closed_by_peer();
  for (auto& s : idle) open += !s->closed_by_peer();
  EXPECT_EQ(open, 150) << "answered only after the read timeout";
  // Then the read timeout closes every one of them.
  int cut = 0;
  const auto end = Clock::now() + 30s;
  do {
    std::this_thread::sleep_for(50ms);
    cut = 0;
    for (auto& s : slow) cut += s->closed_by_peer();
    for (auto& s : idle) cut += s->closed_by_peer();
  } while (cut < 150 && Clock::now() < end);
  EXPECT_EQ(cut, 150) << "the read timeout closes slow and silent connections";
  EXPECT_TRUE(state_answered());
}

// The same for plain HTTP: a client that asks and never reads is cut once a write has made no
// progress for the timeout, and the server goes on answering others meanwhile.
TEST_F(Resilience, StuckHttpReaderIsCutByTheWriteTimeout) {
  http::ServerOptions o = options();
  o.read_timeout_s = 2;
  start(o);
  RawSocket stuck(port_, 4096);
  ASSERT_TRUE(stuck.ok());
  // 200 pipelined requests for the 45 KB OpenAPI document: 9 MB of answers, far more than a
  // 4 KiB window and the server's send buffer hold.
  std::string asks;
  for (int i = 0; i < 200; ++i) asks += "GET /api/openapi.json HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  stuck.send(asks);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(state_answered()) << "others are answered while the reader is stuck";
  // Not reading for twice the timeout: the blocked write is then past it.
  std::this_thread::sleep_for(4s);
  EXPECT_TRUE(state_answered());
  // What the server had written before the cut still arrives, then the end of the connection.
  std::string got;
  const bool ended = stuck.read_to_end(got, 30s);
  EXPECT_TRUE(ended) << "the connection was not ended";
  std::size_t answers = 0;
  for (std::size_t at = got.find("HTTP/1.1 200"); at != std::string::npos; at = got.find("HTTP/1.1 200", at + 1)) ++answers;
  EXPECT_GT(answers, 0u);
  EXPECT_LT(answers, 200u) << "every answer was written: nothing cut the stuck reader";
}

TEST_F(Resilience, StuckReaderIsCutWhileOthersKeepReceiving) { stuck_reader_is_cut("/ws", {}, ""); }

// The write timeout is per write, not per connection: a client whose small receive window keeps
// a write in flight most of the time, but which reads on, outlives many timeouts.
TEST_F(Resilience, SteadyReaderOutlivesManyWriteTimeouts) {
  ASSERT_NO_FATAL_FAILURE(start_long_run(1));
  WsClient narrow(port_, "/ws", {}, 4096);
  ASSERT_TRUE(narrow.connected());
  ASSERT_EQ(post("/api/speed", {{"factor", "max"}}).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  // 300 batches at 30 a second: ten write timeouts at the least, however fast the machine.
  int batches = 0;
  while (batches < 300) {
    auto m = narrow.recv(10s);  // patience, not a rate
    ASSERT_TRUE(m) << "the reader was cut after " << batches << " batches";
    batches += m->find("\"type\":\"samples\"") != std::string::npos;
  }
  EXPECT_EQ(metric("hstsim_ws_clients"), 1.0);
}

TEST_F(Resilience, StuckFoxgloveReaderIsCutWhileOthersKeepReceiving) {
  stuck_reader_is_cut("/foxglove", {{"Sec-WebSocket-Protocol", "foxglove.websocket.v1"}},
                      R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
}

/// A renderer that always fails.
class FailingSnapshots : public http::SnapshotService {
 public:
  bool render(const Request&, Done done) override {
    std::thread([done] { done({}, "GL context lost"); }).detach();
    return true;
  }
  std::string backend() const override { return "failing"; }
};

TEST_F(Resilience, RendererFailureIs500) {
  FailingSnapshots snapshots;
  start(options(), &snapshots);
  const Reply r = request(port_, "GET", "/api/snapshot.png?width=320&height=200");
  EXPECT_EQ(r.status, 500);
  EXPECT_NE(r.body.find("GL context lost"), std::string::npos);
  EXPECT_EQ(get_json("/api/health")["renderer"], "failing");
  EXPECT_EQ(request(port_, "GET", "/api/state").status, 200);
}

}  // namespace
}  // namespace hstsim::testing_client
