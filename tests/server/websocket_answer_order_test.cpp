// A command's answer reaches the client before the command's effects. The simulation thread
// posts the answer onto the WebSocket session's executor; the stream's timer, which runs there,
// may already be queued ahead of it and then carries the effect (the fault_start of a fault
// that starts at once). deliver() must therefore queue behind what was posted, never run the
// tick inside the timer's handler. Driven here on one I/O thread that the test orders by hand:
// no sleep, no race to win, the same result under any load or sanitizer.

#include <gtest/gtest.h>

#include <future>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "engine/runtime/sim_runner.hpp"
#include "paper_cases.hpp"
#include "server/http/api.hpp"
#include "server/http/dashboard_protocol.hpp"
#include "server/http/live_session.hpp"
#include "server/http/request_guard.hpp"
#include "server/http/server_metrics.hpp"
#include "server/http/server_state.hpp"
#include "server/http/session_registry.hpp"
#include "server/http/websocket_session.hpp"
#include "test_client.hpp"

namespace hstsim::http {
namespace {

using testing_client::WsClient;

const std::string kAck = R"({"type":"ack","id":"c8","fault_id":4})";
const std::string kFaultStart = R"({"type":"event","kind":"fault_start","id":4})";

TEST(WebSocketAnswerOrder, AnAnswerPostedBeforeATickGoesOutBeforeTheTicksEvents) {
  runtime::SimRunner runner(fixtures::paper_case(1));
  auto live = std::make_shared<LiveSession>(runner, "root", runtime::WallClock::steady());
  SessionRegistry sessions(SessionOptions{}, runtime::WallClock::steady());
  RequestGuard guard(GuardOptions{});
  ServerMetrics metrics;
  Api api(sessions, guard, metrics, nullptr, nullptr);
  auto state = std::make_shared<ServerState>(sessions, api, guard, metrics, SessionLimits{});

  net::io_context ioc;
  auto work = net::make_work_guard(ioc);
  tcp::acceptor acceptor(ioc, tcp::endpoint(net::ip::make_address("127.0.0.1"), 0));
  const int port = acceptor.local_endpoint().port();
  auto connecting = std::async(std::launch::async, [port] { return std::make_unique<WsClient>(port); });
  tcp::socket socket(ioc);
  acceptor.accept(socket);
  beast::flat_buffer buffer;
  bhttp::request<bhttp::string_body> upgrade;
  bhttp::read(socket, buffer, upgrade);
  std::thread io([&] { ioc.run(); });
  auto ws = std::make_shared<WebSocketSession>(
      std::move(socket), state, live, std::make_unique<DashboardProtocol>(runner, live->histories, live->binary_histories));
  ws->run(std::move(upgrade));
  std::unique_ptr<WsClient> client = connecting.get();
  ASSERT_TRUE(client->connected());

  // The timer's handler on the session's executor, the answer already posted ahead of its tick.
  Broadcast tick;
  tick.events.push_back({1'000'000, 0, std::make_shared<const std::string>(kFaultStart)});
  net::post(ioc, [&] {
    ws->send_control(WsFrame::text(kAck));
    ws->deliver(std::make_shared<const Broadcast>(std::move(tick)));
  });
  std::optional<std::string> first;
  for (auto m = client->recv(); m; m = client->recv())  // the hello and history come first
    if (*m == kAck || *m == kFaultStart) {
      first = m;
      break;
    }
  ASSERT_TRUE(first.has_value()) << "neither the answer nor the event arrived";
  EXPECT_EQ(*first, kAck) << "the tick's event overtook the answer posted before it";
  EXPECT_EQ(client->recv(), kFaultStart);

  client.reset();
  ws->close();
  ws.reset();
  work.reset();
  ioc.stop();
  io.join();
}

}  // namespace
}  // namespace hstsim::http
