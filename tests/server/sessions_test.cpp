// Sessions over real sockets: POST /api/sessions makes a run of one's own under /s/{id}/, which
// no other session's commands touch; its id lets anyone watch it, its token (or the operator's)
// lets one steer it; the cap refuses with 429 and changes nothing; DELETE ends one; the root
// session at /api is the server without sessions. And the registry's idle expiry on a synthetic
// clock.

#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>
#include <atomic>
#include <thread>
#include <vector>

#include <sys/wait.h>

#include "manual_clock.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/http/session_registry.hpp"
#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

class Sessions : public ServerFixture {
 protected:
  struct Created {
    std::string id, token;
    json body;
  };
  Created create(const json& body = nullptr, int expected = 201) {
    const Reply r = body.is_null() ? request(port_, "POST", "/api/sessions") : post("/api/sessions", body);
    EXPECT_EQ(r.status, expected) << r.body;
    const json j = json::parse(r.body, nullptr, false);
    if (r.status != 201) return {"", "", j};
    return {j["id"], j["token"], j};
  }
  static std::map<std::string, std::string> bearer(const std::string& token) { return {{"Authorization", "Bearer " + token}}; }
  Reply steer(const Created& s, const std::string& path, const json& body, const std::string& token) {
    return request(port_, "POST", "/s/" + s.id + path, body.dump(), bearer(token));
  }
  json state(const std::string& prefix) { return get_json(prefix + "/api/state"); }
  /// Sends a 5-step control command with `id` and returns its answer (ack or error; null if none
  /// came), passing over the stream's messages.
  static json step_over(WsClient& c, int id) {
    c.send(json{{"type", "command"}, {"op", "control"}, {"action", "step"}, {"steps", 5}, {"id", id}}.dump());
    for (int i = 0; i < 200; ++i) {
      const auto msg = c.recv(2s);
      if (!msg) break;
      const json j = json::parse(*msg, nullptr, false);
      if (j.is_object() && j.contains("id") && j["id"] == id) return j;
    }
    return nullptr;
  }
};

TEST_F(Sessions, ACreatedSessionIsARunOfItsOwnThatNoOtherCommandTouches) {
  start();
  const Created a = create(), b = create({{"preset", "paper-case1"}});
  ASSERT_EQ(a.id.size(), 32u);
  ASSERT_EQ(a.token.size(), 64u);
  EXPECT_NE(a.id, b.id);
  EXPECT_EQ(a.body["links"]["dashboard"], "/s/" + a.id + "/");
  EXPECT_EQ(state("/s/" + a.id)["scenario"], "paper-case2") << "no body: the server's scenario";
  EXPECT_EQ(state("/s/" + b.id)["scenario"], "paper-case1");

  // Steps, a fault, a gain change and a speed in a; a reset in b; nothing of it in the root.
  ASSERT_EQ(steer(a, "/api/control", {{"action", "step"}, {"steps", 3000}}, a.token).status, 200);
  ASSERT_EQ(steer(a, "/api/faults", {{"motor", 4}, {"effectiveness", 0.5}}, a.token).status, 201);
  ASSERT_EQ(steer(a, "/api/gains", {{"r2", 2.5}}, a.token).status, 200);
  ASSERT_EQ(steer(a, "/api/speed", {{"factor", 50}}, a.token).status, 200);
  ASSERT_EQ(steer(b, "/api/control", {{"action", "step"}, {"steps", 700}}, b.token).status, 200);
  ASSERT_EQ(steer(b, "/api/control", {{"action", "reset"}}, b.token).status, 200);
  const json sa = state("/s/" + a.id), sb = state("/s/" + b.id), root = state("");
  EXPECT_EQ(sa["steps"], 3000);
  EXPECT_EQ(sa["speed"], 50);
  EXPECT_EQ(sb["steps"], 0);
  EXPECT_EQ(root["steps"], 0);
  EXPECT_EQ(root["speed"], 1);
  EXPECT_EQ(root["gains"], get_json("/api/gains")) << "the root's gains";
  EXPECT_NE(get_json("/s/" + a.id + "/api/gains")["r2"], get_json("/api/gains")["r2"]);
  const json root_faults = get_json("/api/faults"), a_faults = get_json("/s/" + a.id + "/api/faults");
  EXPECT_EQ(a_faults.size(), root_faults.size() + 1) << a_faults.dump();

  // Its export is its own, and the commands a steered are in it.
  const json exported = get_json("/s/" + a.id + "/api/session/scenario");
  EXPECT_EQ(exported["schedule"].size(), get_json("/api/session/scenario")["schedule"].size() + 2)
      << "the fault and the gain change, at their times";
  // The root's dashboard files are every session's.
  EXPECT_EQ(request(port_, "GET", "/s/" + a.id + "/").status, 200);
  EXPECT_EQ(request(port_, "GET", "/s/" + a.id + "/js/app.js").body, "console.log('hi');");
  const Reply bare = request(port_, "GET", "/s/" + a.id + "?x=1");
  EXPECT_EQ(bare.status, 308);
  EXPECT_EQ(bare.headers.at("location"), "/s/" + a.id + "/?x=1");
}

TEST_F(Sessions, TheIdWatchesTheTokenSteersAndAnotherTokenIsRefused) {
  http::ServerOptions o = options();
  o.token = "operator-secret";
  start(o);
  const Created a = create(), b = create();
  const std::string p = "/s/" + a.id;
  const json before = state(p);
  // Reads need only the id.
  EXPECT_EQ(request(port_, "GET", p + "/api/trace?max_points=10").status, 200);
  // No token: 401; b's token: 403; a wrong one: 403; nothing changed.
  const json step = {{"action", "step"}, {"steps", 10}};
  const Reply none = post(p + "/api/control", step);
  EXPECT_EQ(none.status, 401) << none.body;
  EXPECT_EQ(none.headers.at("www-authenticate"), "Bearer");
  EXPECT_EQ(steer(a, "/api/control", step, b.token).status, 403);
  EXPECT_EQ(steer(a, "/api/control", step, "0000").status, 403);
  EXPECT_EQ(request(port_, "DELETE", "/api/sessions/" + a.id, "", bearer(b.token)).status, 403);
  EXPECT_EQ(state(p)["steps"], before["steps"]);
  // Its token and the operator's steer it; a's token does not steer the root.
  EXPECT_EQ(steer(a, "/api/control", step, a.token).status, 200);
  EXPECT_EQ(steer(a, "/api/control", step, "operator-secret").status, 200);
  EXPECT_EQ(state(p)["steps"], 20);
  EXPECT_EQ(request(port_, "POST", "/api/control", step.dump(), bearer(a.token)).status, 401);

  // The list is the operator's: none 401, a session's token 403; it holds both sessions.
  EXPECT_EQ(request(port_, "GET", "/api/sessions").status, 401);
  EXPECT_EQ(request(port_, "GET", "/api/sessions", "", bearer(a.token)).status, 403);
  const Reply list = request(port_, "GET", "/api/sessions", "", bearer("operator-secret"));
  ASSERT_EQ(list.status, 200);
  const json l = json::parse(list.body);
  ASSERT_EQ(l["sessions"].size(), 2u);
  EXPECT_EQ(l["sessions"][0]["id"], a.id);
  EXPECT_FALSE(l["sessions"][0].contains("token")) << "a token is told once, to its creator";
  // Neither ids nor tokens reach the metrics.
  const Reply m = request(port_, "GET", "/metrics");
  EXPECT_EQ(m.body.find(a.id), std::string::npos);
  EXPECT_EQ(m.body.find(a.token), std::string::npos);
  EXPECT_EQ(metric("hstsim_sessions_open"), 2.0);
  EXPECT_EQ(metric("hstsim_sessions_created_total"), 2.0);

  // Its WebSocket: the id watches (commands refused), the token steers, another token is refused.
  {
    WsClient watch(port_, p + "/ws");
    ASSERT_TRUE(watch.connected());
    const json refused = step_over(watch, 7);
    EXPECT_EQ(refused.value("type", ""), "error") << refused.dump();
    EXPECT_EQ(refused["error"]["field"], "token") << "a watch-only connection's command is refused naming the token";
    WsClient other(port_, p + "/ws?token=" + b.token);
    EXPECT_FALSE(other.connected());
    EXPECT_EQ(other.refusal_status(), 403);
    WsClient own(port_, p + "/ws?token=" + a.token);
    ASSERT_TRUE(own.connected());
    EXPECT_EQ(step_over(own, 8).value("type", ""), "ack");
  }
  EXPECT_EQ(state(p)["steps"], 25);
  EXPECT_EQ(state("")["steps"], 0) << "the root session took none of it";
}

TEST_F(Sessions, FoxgloveNamesTheSessionAndAWatcherCannotSetItsParameters) {
  start();
  const Created a = create();
  const std::map<std::string, std::string> fox = {{"Sec-WebSocket-Protocol", "foxglove.sdk.v1"}};
  auto first_json = [](WsClient& c) {
    for (int i = 0; i < 20; ++i) {
      const auto m = c.recv(2s);
      if (!m) break;
      if (c.last_binary()) continue;
      const json j = json::parse(*m, nullptr, false);
      if (j.is_object() && j.contains("op")) return j;
    }
    return json();
  };
  WsClient watch(port_, "/s/" + a.id + "/foxglove", fox);
  ASSERT_TRUE(watch.connected());
  const json info = first_json(watch);
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["sessionId"], a.id);
  const json gains0 = get_json("/s/" + a.id + "/api/gains");
  watch.send(R"({"op":"setParameters","parameters":[{"name":"r2","value":2.5}]})");
  bool refused = false;
  for (int i = 0; i < 50 && !refused; ++i) {
    const auto m = watch.recv(2s);
    if (!m) break;
    if (watch.last_binary()) continue;
    const json j = json::parse(*m, nullptr, false);
    refused = j.value("op", "") == "status" && j.value("message", "").find("token") != std::string::npos;
  }
  EXPECT_TRUE(refused) << "a watch-only Foxglove client's parameter change is refused naming the token";
  EXPECT_EQ(get_json("/s/" + a.id + "/api/gains"), gains0);
  // The root's Foxglove endpoint names the process, not a session.
  WsClient root(port_, "/foxglove", fox);
  ASSERT_TRUE(root.connected());
  EXPECT_NE(first_json(root)["sessionId"], a.id);
}

TEST_F(Sessions, TheCapRefusesWith429AndDeleteEndsASession) {
  http::ServerOptions o = options();
  o.max_sessions = 2;
  start(o);
  const Created a = create(), b = create();
  const Created refused = create(nullptr, 429);
  const Reply again = request(port_, "POST", "/api/sessions");
  EXPECT_EQ(again.status, 429);
  EXPECT_FALSE(again.headers.count("retry-after") == 0 || again.headers.at("retry-after").empty());
  EXPECT_NE(again.body.find("2"), std::string::npos) << again.body;
  EXPECT_EQ(metric("hstsim_sessions_refused_total"), 2.0);
  // A bad body is refused, naming the field, and creates nothing.
  ASSERT_EQ(request(port_, "DELETE", "/api/sessions/" + b.id, "", bearer(b.token)).status, 200);
  const Reply bad = post("/api/sessions", {{"preset", "paper-case9"}});
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_NE(bad.body.find("preset"), std::string::npos);
  EXPECT_EQ(metric("hstsim_sessions_open"), 1.0);
  // Ended: its paths answer 404, its WebSocket is refused; the other session goes on.
  EXPECT_EQ(request(port_, "GET", "/s/" + b.id + "/api/state").status, 404);
  EXPECT_EQ(request(port_, "DELETE", "/api/sessions/" + b.id, "", bearer(b.token)).status, 404);
  WsClient gone(port_, "/s/" + b.id + "/ws");
  EXPECT_FALSE(gone.connected());
  EXPECT_EQ(gone.refusal_status(), 404);
  EXPECT_EQ(request(port_, "GET", "/s/" + a.id + "/api/state").status, 200);
  const Created c = create();
  EXPECT_EQ(c.id.size(), 32u) << "a place is free again";
  // The server's endpoints are not inside a session.
  EXPECT_EQ(request(port_, "GET", "/s/" + a.id + "/api/sessions").status, 404);
}

TEST_F(Sessions, DeletingASessionClosesItsClients) {
  start();
  const Created a = create();
  WsClient c(port_, "/s/" + a.id + "/ws");
  ASSERT_TRUE(c.connected());
  ASSERT_TRUE(c.recv(2s).has_value()) << "the hello";
  ASSERT_EQ(request(port_, "DELETE", "/api/sessions/" + a.id, "", bearer(a.token)).status, 200);
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (c.recv(1s) && std::chrono::steady_clock::now() < end) {
  }
  EXPECT_EQ(c.close_code(), 1001) << "going away";
}

TEST_F(Sessions, AnInstanceNameLeadsItsSessionIdsSoThatAProxyCanRouteThem) {
  http::ServerOptions o = options();
  o.instance = "hstsim-2";
  start(o);
  const Created a = create();
  EXPECT_EQ(a.id.rfind("hstsim-2-", 0), 0u) << a.id;
  EXPECT_EQ(a.id.size(), 9u + 32u);
  EXPECT_EQ(state("/s/" + a.id)["scenario"], "paper-case2");
  for (const char* bad : {"-x", "x-", "Upper", "a_b", ""}) {
    if (!*bad) continue;  // empty: no instance name, which is allowed
    o.instance = bad;
    try {
      http::HttpServer refused(*runner_, nullptr, o);
      ADD_FAILURE() << bad << " was taken as an instance name";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--instance"), std::string::npos) << e.what();
    }
  }
}

TEST_F(Sessions, WithoutARootSessionOnlyCreatedOnesRunAndTheServerStillAnswersForItself) {
  http::ServerOptions o = options();
  o.session_scenario = runtime::LoadScenario{codec::load_scenario("paper-case1"), {}};
  server_ = std::make_unique<http::HttpServer>(nullptr, nullptr, o);
  server_->start();
  port_ = server_->port();
  EXPECT_EQ(get_json("/api/health")["status"], "ok");
  EXPECT_EQ(request(port_, "GET", "/api/openapi.json").status, 200);
  const Reply none = request(port_, "GET", "/api/state");
  EXPECT_EQ(none.status, 404);
  EXPECT_NE(none.body.find("session"), std::string::npos) << none.body;
  WsClient ws(port_, "/ws");
  EXPECT_FALSE(ws.connected());
  EXPECT_EQ(ws.refusal_status(), 404);
  const Created a = create();
  EXPECT_EQ(state("/s/" + a.id)["scenario"], "paper-case1") << "the server's scenario for sessions";
  EXPECT_EQ(get_json("/s/" + a.id + "/api/health")["status"], "ok");
  EXPECT_EQ(request(port_, "GET", "/").status, 200) << "the dashboard, to create one from";
  // What is the server's, not a session's, answers too: the presets, the lines, the metrics
  // (the sessions' figures; no runner's, there being no root run), a wrong method's 405.
  EXPECT_FALSE(get_json("/api/scenarios").contains("current"));
  EXPECT_EQ(get_json("/s/" + a.id + "/api/scenarios")["current"], "paper-case1");
  EXPECT_EQ(request(port_, "GET", "/api/lines").status, 200);
  const Reply m = request(port_, "GET", "/metrics");
  ASSERT_EQ(m.status, 200);
  EXPECT_NE(m.body.find("\nhstsim_sessions_open 1"), std::string::npos) << m.body.substr(0, 400);
  EXPECT_EQ(m.body.find("hstsim_sim_steps_total"), std::string::npos);
  EXPECT_NE(request(port_, "GET", "/s/" + a.id + "/metrics").body.find("hstsim_sim_steps_total"), std::string::npos);
  const Reply wrong = request(port_, "PUT", "/api/sessions");
  EXPECT_EQ(wrong.status, 405);
  EXPECT_EQ(wrong.headers.count("allow"), 1u);
}

TEST_F(Sessions, ConcurrentCreateSteerAndDeleteKeepEachSessionItsOwn) {
  // Four clients at once, each creating sessions, steering its own, watching it over /ws and
  // ending it, while the broadcaster streams to all: under ThreadSanitizer this is the race test
  // of the registry, the sessions' client lists and the per-session state caches.
  http::ServerOptions o = options();
  o.max_sessions = 8;
  start(o);
  std::atomic<int> wrong{0}, done{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 4; ++c)
    clients.emplace_back([&, c] {
      for (int round = 0; round < 3; ++round) {
        const Reply made = request(port_, "POST", "/api/sessions");
        if (made.status != 201) {
          ++wrong;
          continue;
        }
        const json j = json::parse(made.body);
        const std::string p = "/s/" + j["id"].get<std::string>(), token = j["token"];
        const int steps = 100 * (c + 1) + round;
        WsClient watch(port_, p + "/ws");
        const Reply stepped = request(port_, "POST", p + "/api/control", json{{"action", "step"}, {"steps", steps}}.dump(),
                                      bearer(token));
        const json st = json::parse(request(port_, "GET", p + "/api/state").body, nullptr, false);
        if (stepped.status != 200 || !st.is_object() || st["steps"] != steps || !watch.connected()) ++wrong;
        if (request(port_, "DELETE", "/api/sessions/" + j["id"].get<std::string>(), "", bearer(token)).status != 200) ++wrong;
        ++done;
      }
    });
  for (std::thread& t : clients) t.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(done.load(), 12);
  EXPECT_EQ(metric("hstsim_sessions_open"), 0.0);
  EXPECT_EQ(metric("hstsim_sessions_created_total"), 12.0);
  EXPECT_EQ(state("")["steps"], 0) << "the root session took none of it";
}

TEST_F(Sessions, EachSessionsExportReplaysItsOwnRunBitForBit) {
  start();
  const Created a = create(), b = create();
  auto ok = [](const Reply& r) { ASSERT_TRUE(r.status == 200 || r.status == 201) << r.body; };
  ok(steer(a, "/api/control", {{"action", "step"}, {"steps", 20000}}, a.token));
  ok(steer(b, "/api/control", {{"action", "step"}, {"steps", 7000}}, b.token));
  ok(steer(a, "/api/faults", {{"motor", 5}, {"force", json::array({{{"const", 1.5e5}}})}}, a.token));
  ok(steer(b, "/api/faults", {{"motor", 2}, {"effectiveness", 0.3}}, b.token));
  ok(steer(b, "/api/gains", {{"r2", 4.0}}, b.token));
  ok(steer(a, "/api/gains", {{"r2", 2.5}}, a.token));
  ok(steer(a, "/api/control", {{"action", "step"}, {"steps", 30000}}, a.token));
  const std::string p = "/s/" + a.id;
  const double t_end = state(p)["t"];
  const json exported = get_json(p + "/api/session/scenario");
  ASSERT_EQ(exported["schedule"].size(), get_json("/api/scenario")["schedule"].size() + 2) << "a's fault and gains, not b's";

  // hstsim run on a's export, to where a is.
  const std::filesystem::path file = base_ / "a-session.json", out = base_ / "a-replay";
  std::ofstream(file) << exported.dump();
  char until[32];
  std::snprintf(until, sizeof until, "%.17g", t_end);
  const std::string cmd = std::string(HSTSIM_BIN) + " run --quiet --scenario " + file.string() + " --duration " + until +
                          " --out " + out.string();
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
  std::ifstream tf(out / "trace.csv");
  std::string line;
  std::getline(tf, line);
  std::vector<std::string> names;
  for (std::stringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  auto col = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  const auto ix = col("x"), ie = col("e"), iF = col("F");
  std::map<std::string, std::vector<std::string>> replay;  // by the CSV's time text (12 digits)
  for (std::string row; std::getline(tf, row);) {
    std::vector<std::string> cells;
    for (std::stringstream r(row); std::getline(r, line, ',');) cells.push_back(line);
    replay[cells[0]] = cells;
  }

  // a's live history (raw: the last 50 s), every value exact in JSON, at the rows they share.
  const json live = get_json(p + "/api/trace?from=" + std::to_string(t_end - 50) + "&max_points=1000000");
  ASSERT_FALSE(live["envelope"].get<bool>());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < live["t"].size(); ++i) {
    char tb[32];
    const auto res = std::to_chars(tb, tb + sizeof tb, live["t"][i].get<double>(), std::chars_format::general, 12);
    const auto it = replay.find(std::string(tb, res.ptr));
    if (it == replay.end()) continue;
    EXPECT_EQ(std::stod(it->second[static_cast<std::size_t>(ix)]), live["x"][i].get<double>()) << "x at " << it->first;
    EXPECT_EQ(std::stod(it->second[static_cast<std::size_t>(ie)]), live["e"][i].get<double>()) << "e at " << it->first;
    EXPECT_EQ(std::stod(it->second[static_cast<std::size_t>(iF)]), live["F"][i].get<double>()) << "F at " << it->first;
    ++compared;
  }
  EXPECT_GT(compared, 400u) << "rows at 0.1 s over 50 s";
}

TEST(SessionRegistry, AnIdleSessionExpiresOnTheClockOneWithAClientDoesNot) {
  runtime::testing::ManualClock clock;
  http::SessionOptions o;
  o.idle_timeout = std::chrono::seconds(60);
  o.initial = {codec::load_scenario("paper-case1"), {}};
  http::SessionRegistry reg(o, clock);
  const auto idle = reg.create(o.initial), watched = reg.create(o.initial);
  ASSERT_TRUE(idle && watched);
  struct Client final : http::StreamClient {
    void deliver(std::shared_ptr<const http::Broadcast>) override {}
    void close() override { closed = true; }
    bool closed = false;
  };
  auto client = std::make_shared<Client>();
  watched->join(client);
  clock.advance(std::chrono::seconds(59));
  EXPECT_EQ(reg.expire(), 0u);
  idle->touch();  // a request: its idle time starts again
  clock.advance(std::chrono::seconds(59));
  EXPECT_EQ(reg.expire(), 0u);
  clock.advance(std::chrono::seconds(1));
  EXPECT_EQ(reg.expire(), 1u);
  EXPECT_EQ(reg.find(idle->id()), nullptr);
  EXPECT_NE(reg.find(watched->id()), nullptr) << "a client is connected";
  watched->leave(client.get());  // idle from now
  clock.advance(std::chrono::seconds(59));
  EXPECT_EQ(reg.expire(), 0u);
  clock.advance(std::chrono::seconds(1));
  EXPECT_EQ(reg.expire(), 1u);
  const http::SessionCounts n = reg.counts();
  EXPECT_EQ(n.open, 0u);
  EXPECT_EQ(n.created, 2u);
  EXPECT_EQ(n.expired, 2u);
  EXPECT_FALSE(idle->runner().submit(runtime::Control{})) << "an ended session's runner takes no command";
}

}  // namespace
}  // namespace hstsim::testing_client
