// The REST API over real sockets: every endpoint, a catalogue of bad inputs each answered 4xx
// naming the field with the state unchanged afterwards, static files, the guards, the OpenAPI
// document walked against what the server does.

#include <gtest/gtest.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <thread>
#include <vector>

#include "engine/core/gain_rules.hpp"
#include "engine/core/mode_label.hpp"
#include "hstsim_version.hpp"
#include "server/render/snapshot_look.hpp"
#include "server/codec/scenario_request.hpp"
#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

class RestApi : public ServerFixture {
 protected:
  void SetUp() override {
    ServerFixture::SetUp();
    start();
    // A state worth protecting: past t = 0, gains at their preset values.
    ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 1000}}).status, 200);
  }
};

TEST_F(RestApi, HealthAndState) {
  const json h = get_json("/api/health");
  EXPECT_EQ(h["status"], "ok");
  EXPECT_TRUE(h.contains("version"));
  const json s = get_json("/api/state");
  for (const char* k : {"t", "running", "speed", "scenario", "sample", "estimates", "faults", "gains", "status"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_NEAR(s["t"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(s["scenario"], "paper-case2");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(s["sample"]["motor_force"].size(), 16u);
  for (const char* k : {"t", "x", "v", "xm", "vm", "e", "ev", "F", "nu0"}) EXPECT_TRUE(s["sample"].contains(k)) << k;
}

// GET /api/state on a keep-alive HTTP/1.1 connection is written as one buffer framed once per
// snapshot (FramedAnswer); it must be the very answer the connection frames itself, here for a
// request that closes the connection, but for its Connection header.
TEST_F(RestApi, StateFramedOnceIsTheConnectionsOwnAnswer) {
  const std::string get = "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_) + "\r\n";
  const std::string raw = raw_exchange(port_, get + "\r\n" + get + "\r\n" + get + "Connection: close\r\n\r\n");
  const std::size_t second = raw.find("HTTP/1.1 ", 1);
  const std::size_t third = second == std::string::npos ? second : raw.find("HTTP/1.1 ", second + 1);
  ASSERT_NE(third, std::string::npos) << raw;
  const std::string framed = raw.substr(0, second), again = raw.substr(second, third - second);
  std::string own = raw.substr(third);
  const std::string connection = "Connection: close\r\n";
  const std::size_t at = own.find(connection);
  ASSERT_NE(at, std::string::npos) << own;
  own.erase(at, connection.size());
  EXPECT_EQ(framed.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << framed;
  EXPECT_EQ(framed, own);
  EXPECT_EQ(again, framed);
}

// A connection keeps the request the Api sees from one request to the next (its storage reused):
// nothing of one request may reach the next, here the first one's Content-Type and query.
TEST_F(RestApi, NothingOfARequestReachesTheNextOnItsConnection) {
  const std::string host = "Host: 127.0.0.1:" + std::to_string(port_) + "\r\n";
  const std::string body = R"({"factor":2})";
  const std::string json_post = "POST /api/speed?x=1 HTTP/1.1\r\n" + host + "Content-Type: application/json\r\nContent-Length: " +
                                std::to_string(body.size()) + "\r\n\r\n" + body;
  const std::string bare_post = "POST /api/speed HTTP/1.1\r\n" + host + "Content-Length: " + std::to_string(body.size()) +
                                "\r\nConnection: close\r\n\r\n" + body;
  const std::string raw = raw_exchange(port_, json_post + bare_post);
  const std::size_t second = raw.find("HTTP/1.1 ", 1);
  ASSERT_NE(second, std::string::npos) << raw;
  EXPECT_EQ(raw.rfind("HTTP/1.1 200 ", 0), 0u) << raw.substr(0, second);
  EXPECT_EQ(raw.compare(second, 13, "HTTP/1.1 415 "), 0) << "the second request sent no Content-Type: " << raw.substr(second);
}

// The version is written once (CMake's project version): the health answer, the WebSocket hello,
// the OpenAPI document and `hstsim --version` all say it.
TEST_F(RestApi, OneVersionEverywhere) {
  const std::string v = kVersion;
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(get_json("/api/health")["version"], v);
  EXPECT_EQ(get_json("/api/openapi.json")["info"]["version"], v);
  WsClient ws(port_);
  ASSERT_TRUE(ws.connected());
  const auto hello = ws.recv();
  ASSERT_TRUE(hello);
  EXPECT_EQ(json::parse(*hello)["version"], v);
  std::string out;
  FILE* p = popen((std::string(HSTSIM_BIN) + " --version").c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  EXPECT_EQ(pclose(p), 0);
  EXPECT_EQ(out, "hstsim " + v + "\n");
}

TEST_F(RestApi, ControlAndSpeed) {
  ASSERT_EQ(post("/api/speed", {{"factor", "max"}}).status, 200);
  EXPECT_EQ(get_json("/api/state")["speed"], "max");
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  // Running as fast as it goes: 5 s of simulated time comes (patience, not a rate).
  json running = get_json("/api/state");
  for (int i = 0; i < 2000 && running["t"].get<double>() <= 5.0; ++i) {
    std::this_thread::sleep_for(10ms);
    running = get_json("/api/state");
  }
  EXPECT_TRUE(running["running"].get<bool>());
  EXPECT_GT(running["t"].get<double>(), 5.0);
  ASSERT_EQ(post("/api/control", {{"action", "pause"}}).status, 200);
  const double t = get_json("/api/state")["t"];
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(get_json("/api/state")["t"].get<double>(), t);
  const Reply step = post("/api/control", {{"action", "step"}, {"steps", 10}});
  ASSERT_EQ(step.status, 200);
  EXPECT_NEAR(json::parse(step.body)["state"]["t"].get<double>(), t + 0.01, 1e-9);
  ASSERT_EQ(post("/api/speed", {{"factor", 250}}).status, 200);
  EXPECT_EQ(get_json("/api/state")["speed"], 250.0);
  ASSERT_EQ(post("/api/control", {{"action", "reset"}}).status, 200);
  EXPECT_EQ(get_json("/api/state")["t"], 0.0);
}

TEST_F(RestApi, ScenariosAndLoading) {
  const json list = get_json("/api/scenarios");
  ASSERT_GE(list["presets"].size(), 5u);
  EXPECT_EQ(list["current"], "paper-case2");
  const Reply load = post("/api/scenario", {{"preset", "paper-case4"}});
  ASSERT_EQ(load.status, 200) << load.body;
  EXPECT_EQ(get_json("/api/state")["scenario"], "paper-case4");
  EXPECT_EQ(get_json("/api/state")["t"], 0.0);
  json custom = get_json("/api/scenario");
  custom["name"] = "mine";
  custom["train"]["motors"] = 8;
  custom["faults"] = json::array();
  ASSERT_EQ(post("/api/scenario", custom).status, 200);
  const json s = get_json("/api/state");
  EXPECT_EQ(s["scenario"], "mine");
  EXPECT_EQ(s["motors"], 8);
}

// GET /api/scenario is the file as loaded: its own schedule kept, the session's commands left
// to the session export. Posted back, it loads what was loaded.
TEST_F(RestApi, TheScenarioAsLoadedKeepsItsOwnScheduleAndNotTheSessions) {
  json mine = get_json("/api/scenario");
  mine["name"] = "scheduled";
  mine["schedule"] = json::array({{{"at", 5.0}, {"op", "gains"}, {"r2", 2.5}}});
  ASSERT_EQ(post("/api/scenario", mine).status, 200);
  ASSERT_EQ(post("/api/gains", {{"k1", 0.002}}).status, 200);  // a command of the session
  const json loaded = get_json("/api/scenario");
  ASSERT_EQ(loaded["schedule"].size(), 1u) << loaded["schedule"];
  EXPECT_EQ(loaded["schedule"][0]["at"], 5.0);
  EXPECT_EQ(loaded["schedule"][0]["r2"], 2.5);
  EXPECT_EQ(loaded["description"], mine["description"]);
  EXPECT_EQ(get_json("/api/session/scenario")["schedule"].size(), 2u) << "the session export has both";
  // Written back, it reads as the same file.
  ASSERT_EQ(post("/api/scenario", loaded).status, 200);
  EXPECT_EQ(get_json("/api/scenario"), loaded);
}

TEST_F(RestApi, FaultsInjectListRepair) {
  const Reply inj = post("/api/faults", {{"motor", 3}, {"force", json::array({{{"const", 2e5}}})}});
  ASSERT_EQ(inj.status, 201) << inj.body;
  const int id = json::parse(inj.body)["id"];
  EXPECT_EQ(id, 4);
  json faults = get_json("/api/faults");
  ASSERT_EQ(faults.size(), 4u);
  EXPECT_EQ(faults[3]["motor"], 3);
  EXPECT_TRUE(faults[3]["active"].get<bool>());
  EXPECT_EQ(get_json("/api/state")["sample"]["healthy"], 15.0);
  const Reply later = post("/api/faults", {{"motor", 5}, {"effectiveness", 0.5}, {"at", 50}, {"until", 60}});
  ASSERT_EQ(later.status, 201) << later.body;
  EXPECT_TRUE(get_json("/api/faults")[4]["pending"].get<bool>());
  ASSERT_EQ(request(port_, "DELETE", "/api/faults/" + std::to_string(id)).status, 200);
  EXPECT_EQ(get_json("/api/state")["sample"]["healthy"], 16.0);
  const Reply lock = post("/api/faults", {{"motor", 7}, {"lock_in_place", true}});
  ASSERT_EQ(lock.status, 201) << lock.body;
  // The kinds as the scenario file spells them.
  faults = get_json("/api/faults");
  EXPECT_EQ(faults[3]["kind"], "force");
  EXPECT_EQ(faults[4]["kind"], "effectiveness");
  EXPECT_EQ(faults[5]["kind"], "lock_in_place");
  EXPECT_EQ(faults[5]["lock_in_place"], true);
}

TEST_F(RestApi, GainsReadAndPartialUpdate) {
  const json g = get_json("/api/gains");
  for (const char* k : {"r1", "r2", "gamma_a", "gamma_rho", "gamma_xi", "gamma_rho_knu", "gamma_lambda", "k1", "k2", "eps",
                        "switching", "delta0"})
    EXPECT_TRUE(g.contains(k)) << k;
  EXPECT_EQ(g["r2"], 2.0);
  const Reply r = post("/api/gains", {{"r2", 2.5}, {"switching", "sat"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(json::parse(r.body)["gains"]["r2"], 2.5);
  const json after = get_json("/api/gains");
  EXPECT_EQ(after["r2"], 2.5);
  EXPECT_EQ(after["switching"], "sat");
  EXPECT_EQ(after["r1"], g["r1"]);
}

// One table of gains (engine/core/gain_rules.cpp): the schema endpoint, GET /api/gains, the
// generated OpenAPI document and what POST /api/gains and the session export accept all follow
// it. (The dashboard's panel is checked against the schema in tests/web.)
TEST_F(RestApi, GainsComeFromOneTable) {
  std::vector<std::string> table;
  for (const GainInfo& g : gain_table()) table.push_back(g.name);
  const json schema = get_json("/api/gains/schema");
  std::vector<std::string> listed;
  for (const json& g : schema["gains"]) {
    listed.push_back(g["name"]);
    for (const char* k : {"symbol", "unit", "description", "scenario_field", "minimum", "exclusive_minimum"})
      EXPECT_TRUE(g.contains(k)) << g["name"] << " " << k;
  }
  EXPECT_EQ(listed, table);
  EXPECT_EQ(schema["switching"], json({"sign", "sat"}));
  std::set<std::string> with_switching(table.begin(), table.end());
  with_switching.insert("switching");
  std::set<std::string> answered, documented;
  const json gains = get_json("/api/gains"), doc = get_json("/api/openapi.json");
  for (const auto& [k, v] : gains.items()) answered.insert(k);
  for (const auto& [k, v] : doc["components"]["schemas"]["Gains"]["properties"].items()) documented.insert(k);
  EXPECT_EQ(answered, with_switching);
  EXPECT_EQ(documented, with_switching);
  // Each name is accepted by an update (with its current value: nothing changes) and recorded in
  // the session under the same name.
  const json current = get_json("/api/gains");
  json all = json::object();
  for (const std::string& name : table) all[name] = current[name];
  const Reply r = post("/api/gains", all);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(json::parse(r.body)["gains"], current);
  const json entry = get_json("/api/session/scenario")["schedule"].back();
  for (const std::string& name : table) EXPECT_EQ(entry[name], current[name]) << name;
}

TEST_F(RestApi, TraceAsJsonAndCsv) {
  const json t = get_json("/api/trace?from=0.5&to=1.0");
  ASSERT_EQ(t["t"].size(), 51u);  // 100 Hz history
  EXPECT_FALSE(t["envelope"].get<bool>());
  EXPECT_NEAR(t["t"][0].get<double>(), 0.5, 1e-12);
  const json few = get_json("/api/trace?max_points=10");
  EXPECT_LE(few["t"].size(), 10u);
  // every_steps=10: the 100 Hz of the history (the default is the output grid, 0.1 s).
  Reply csv = request(port_, "GET", "/api/trace?format=csv&every_steps=10&from=0&to=0.05");
  ASSERT_EQ(csv.status, 200);
  EXPECT_EQ(csv.headers["content-type"].rfind("text/csv", 0), 0u);
  // The trace CSV's columns (paper-case2: xi0, xi1), named as the JSON names them.
  const std::string header = csv.body.substr(0, csv.body.find('\n'));
  EXPECT_EQ(header, "t,x,v,xm,vm,e,ev,F,nu0,z2,am,mode,healthy,healthy_est,rho_h,rho_true,lambda,V2,dbar,xi0,xi1");
  EXPECT_EQ(std::count(csv.body.begin(), csv.body.end(), '\n'), 7);  // header + 6 rows
  std::size_t columns = 0;
  for (auto it = t.begin(); it != t.end(); ++it) columns += it.value().is_array();
  EXPECT_EQ(columns, 21u) << "the JSON has the CSV's columns";
  for (const char* k : {"am", "rho_true", "dbar", "xi1"}) EXPECT_TRUE(t.contains(k)) << k;
  EXPECT_FALSE(t.contains("xi2"));
}

TEST_F(RestApi, SessionExportAndEvents) {
  ASSERT_EQ(post("/api/gains", {{"r2", 3.0}}).status, 200);
  Reply exp = request(port_, "GET", "/api/session/scenario");
  ASSERT_EQ(exp.status, 200);
  EXPECT_NE(exp.headers["content-disposition"].find("attachment"), std::string::npos);
  const json sc = json::parse(exp.body);
  ASSERT_EQ(sc["schedule"].size(), 1u);
  EXPECT_EQ(sc["schedule"][0]["op"], "gains");
  EXPECT_NEAR(sc["schedule"][0]["at"].get<double>(), 1.0, 1e-12);
  const json ev = get_json("/api/events?since=0");
  bool gains = false;
  for (const json& e : ev["events"]) gains |= e["kind"] == "gains";
  EXPECT_TRUE(gains);
  EXPECT_GT(ev["last"].get<int>(), 0);
}

// Events carry their kind's fields, so that a client reads them instead of parsing the text; the
// state names the scenario's modes with the labels the snapshot draws (one rule).
TEST_F(RestApi, EventsCarryTheirFieldsAndModesTheirLabels) {
  const std::uint64_t since = get_json("/api/events")["last"];
  ASSERT_EQ(post("/api/speed", {{"factor", 250}}).status, 200);
  ASSERT_EQ(post("/api/speed", {{"factor", "max"}}).status, 200);
  const Reply lock = post("/api/faults", {{"motor", 9}, {"lock_in_place", true}, {"at", 2}, {"until", 3}});
  ASSERT_EQ(lock.status, 201) << lock.body;
  ASSERT_EQ(post("/api/gains", {{"r2", 2.5}, {"switching", "sat"}}).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 400000}}).status, 200);  // past t = 400 s: mode 2
  const json events = get_json("/api/events?since=" + std::to_string(since))["events"];
  std::map<std::string, json> first;
  for (const json& e : events) first.emplace(e["kind"].get<std::string>() + (e["kind"] == "speed" ? " " + e["text"].get<std::string>() : ""), e);
  const json& inj = first["fault_injected"];
  EXPECT_EQ(inj["fault_id"], 4);
  EXPECT_EQ(inj["motor"], 9);
  EXPECT_EQ(inj["fault_kind"], "lock_in_place");
  EXPECT_EQ(inj["from"], 2.0);
  EXPECT_EQ(inj["to"], 3.0);
  EXPECT_NE(inj["text"].get<std::string>().find("lock_in_place"), std::string::npos) << "the text says it the same way";
  EXPECT_EQ(first["fault_start"]["motor"], 9);
  EXPECT_EQ(first["fault_start"]["fault_id"], 4);
  EXPECT_EQ(first["fault_end"]["fault_kind"], "lock_in_place");
  EXPECT_EQ(first["gains"]["gains"], json({{"r2", 2.5}, {"switching", "sat"}}));
  EXPECT_EQ(first["speed speed 250x"]["speed"], 250.0);
  EXPECT_EQ(first["speed speed max"]["speed"], "max");
  EXPECT_EQ(first["control"]["action"], "step");
  EXPECT_EQ(first["control"]["steps"], 400000);
  const json& mode = first["mode"];
  EXPECT_EQ(mode["mode"], 2);
  EXPECT_EQ(mode["id"], 1);
  // The modes in the state, labelled as the renderer labels them.
  const Scenario sc = codec::load_scenario("paper-case2");
  const json modes = get_json("/api/state")["modes"];
  ASSERT_EQ(modes.size(), sc.modes.size());
  for (std::size_t i = 0; i < sc.modes.size(); ++i) {
    EXPECT_EQ(modes[i]["mode"], i + 1);
    EXPECT_EQ(modes[i]["from"], sc.modes[i].from);
    EXPECT_EQ(modes[i]["label"], mode_label(sc, i));
  }
  EXPECT_EQ(mode["label"], modes[1]["label"]);
  EXPECT_EQ(modes[1]["label"], "M2: tunnel");
  // A scheduled command refused when its time comes: the error as an error body's entry.
  json sched = get_json("/api/scenario");
  sched["schedule"] = json::array({{{"at", 1}, {"op", "repair"}, {"id", 1}}, {{"at", 2}, {"op", "repair"}, {"id", 1}}});
  ASSERT_EQ(post("/api/scenario", sched).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 3000}}).status, 200);
  json refused, loaded;
  const json after = get_json("/api/events");
  for (const json& e : after["events"]) {
    if (e["kind"] == "command_error") refused = e;
    if (e["kind"] == "scenario") loaded = e;
  }
  ASSERT_FALSE(refused.is_null());
  EXPECT_EQ(refused["error"]["field"], "schedule[1].id");
  EXPECT_EQ(refused["error"]["kind"], "conflict");
  EXPECT_EQ(loaded["scenario"], sched["name"]);
}

TEST_F(RestApi, PrometheusMetrics) {
  get_json("/api/state");
  Reply m = request(port_, "GET", "/metrics");
  ASSERT_EQ(m.status, 200);
  EXPECT_EQ(m.headers["content-type"].rfind("text/plain", 0), 0u);
  for (const char* name : {"hstsim_http_requests_total{", "hstsim_http_request_duration_seconds_bucket", "hstsim_ws_clients",
                           "hstsim_sim_steps_total", "hstsim_realtime_factor", "hstsim_ws_batches_dropped_total"})
    EXPECT_NE(m.body.find(name), std::string::npos) << name;
  EXPECT_NE(m.body.find("route=\"GET /api/state\""), std::string::npos);
}

TEST_F(RestApi, SnapshotWithoutRendererIs503) {
  const Reply r = request(port_, "GET", "/api/snapshot.png");
  EXPECT_EQ(r.status, 503);
}

/// One bad request and what the answer must be.
struct Bad {
  const char* method;
  const char* target;
  const char* body;  // sent as application/json unless content_type says otherwise
  int status;
  const char* field;
  const char* content_type = "application/json";
};

const Bad kBad[] = {
    {"POST", "/api/control", "{}", 400, "action"},
    {"POST", "/api/control", R"({"action":"fly"})", 400, "action"},
    {"POST", "/api/control", R"({"action":5})", 400, "action"},
    {"POST", "/api/control", R"({"action":"step","steps":0})", 400, "steps"},
    {"POST", "/api/control", R"({"action":"step","steps":1.5})", 400, "steps"},
    {"POST", "/api/control", R"({"action":"start","steps":3})", 400, "steps"},
    {"POST", "/api/control", R"({"action":"pause","extra":1})", 400, "extra"},
    {"POST", "/api/control", "not json", 400, ""},
    {"POST", "/api/control", "[1,2]", 400, ""},
    {"POST", "/api/control", R"({"action":"start"})", 415, "Content-Type", "text/plain"},
    {"POST", "/api/speed", R"({"factor":0})", 400, "factor"},
    {"POST", "/api/speed", R"({"factor":1001})", 400, "factor"},
    {"POST", "/api/speed", R"({"factor":"fast"})", 400, "factor"},
    {"POST", "/api/speed", R"({})", 400, "factor"},
    {"POST", "/api/speed", R"({"factor":-5})", 400, "factor"},
    {"POST", "/api/scenario", R"({"preset":"paper-case9"})", 400, "preset"},
    {"POST", "/api/scenario", R"({"preset":3})", 400, "preset"},
    {"POST", "/api/scenario", R"({"duration":-1})", 400, "duration"},
    {"POST", "/api/scenario", R"({"train":{"motors":0}})", 400, "train.motors"},
    {"POST", "/api/scenario", R"({"faults":[{"motor":99,"from":1}]})", 400, "faults[0].motor"},
    {"POST", "/api/scenario", R"({"modes":[{"from":0},{"from":0}]})", 400, "modes[1].from"},
    {"POST", "/api/faults", "{}", 400, "motor"},
    {"POST", "/api/faults", R"({"motor":17})", 400, "motor"},
    {"POST", "/api/faults", R"({"motor":0})", 400, "motor"},
    {"POST", "/api/faults", R"({"motor":"three"})", 400, "motor"},
    {"POST", "/api/faults", R"({"motor":3,"effectiveness":2})", 400, "effectiveness"},
    {"POST", "/api/faults", R"({"motor":3,"at":-5})", 400, "at"},  // a time is >= 0 (the engine's check_fault)
    {"POST", "/api/faults", R"({"motor":3,"until":0.5})", 400, "until"},
    {"POST", "/api/faults", R"({"motor":3,"force":"big"})", 400, "force"},
    {"POST", "/api/faults", R"({"motor":3,"force":1,"lock_in_place":true})", 400, "force"},
    {"POST", "/api/faults", R"({"motor":3,"wobble":1})", 400, "wobble"},
    {"POST", "/api/faults", R"({"motor":1,"at":700})", 409, "motor"},
    {"POST", "/api/faults", R"({"motor":3,"unparam_bound":-1})", 400, "unparam_bound"},
    {"DELETE", "/api/faults/99", "", 404, "id"},
    {"DELETE", "/api/faults/abc", "", 400, "id"},
    {"DELETE", "/api/faults/0", "", 400, "id"},
    {"POST", "/api/gains", "{}", 400, ""},
    {"POST", "/api/gains", R"({"r2":-1})", 400, "r2"},
    {"POST", "/api/gains", R"({"r1":0})", 400, "r1"},
    {"POST", "/api/gains", R"({"gamma_rho":"x"})", 400, "gamma_rho"},
    {"POST", "/api/gains", R"({"switching":"tanh"})", 400, "switching"},
    {"POST", "/api/gains", R"({"eps":0})", 400, "eps"},
    {"POST", "/api/gains", R"({"bogus":1})", 400, "bogus"},
    {"POST", "/api/gains", R"({"k1":-0.1})", 400, "k1"},
    {"POST", "/api/gains", R"({"r2":2.5,"k2":-1})", 400, "k2"},
    {"GET", "/api/trace?from=abc", "", 400, "from"},
    {"GET", "/api/trace?max_points=1", "", 400, "max_points"},
    {"GET", "/api/trace?format=xml", "", 400, "format"},
    {"GET", "/api/trace?from=10&to=5", "", 400, "to"},
    {"GET", "/api/snapshot.png?width=10", "", 400, "width"},
    {"GET", "/api/snapshot.png?height=99999", "", 400, "height"},
    {"GET", "/api/snapshot.png?panels=pie", "", 400, "panels"},
    {"GET", "/api/snapshot.png?panels=error,error", "", 400, "panels"},  // was accepted, then a 500 from the render thread
    {"GET", "/api/snapshot.png?theme=dark", "", 400, "theme"},
    {"GET", "/api/nope", "", 404, ""},
    {"PUT", "/api/state", "", 405, ""},
    {"GET", "/api/control", "", 405, ""},
    {"DELETE", "/api/gains", "", 405, ""},
    {"POST", "/api/state", "{}", 405, ""},
    {"POST", "/api/events", "{}", 405, ""},
    {"GET", "/api/faults/3", "", 405, ""},
};

TEST_F(RestApi, BadInputsAreRefusedNamingTheFieldAndChangeNothing) {
  const json before = fingerprint();
  int n = 0;
  for (const Bad& b : kBad) {
    SCOPED_TRACE(std::string(b.method) + " " + b.target + " " + b.body);
    std::map<std::string, std::string> headers;
    if (*b.body) headers["Content-Type"] = b.content_type;
    const Reply r = request(port_, b.method, b.target, b.body, headers);
    EXPECT_EQ(r.status, b.status) << r.body;
    const json e = json::parse(r.body, nullptr, false);
    ASSERT_TRUE(e.contains("error")) << r.body;
    EXPECT_EQ(e["error"]["field"], b.field) << r.body;
    EXPECT_FALSE(e["error"]["message"].get<std::string>().empty());
    // The status follows the error's kind; refusals of the protocol itself carry none.
    const char* kind = b.status == 400 ? "invalid" : b.status == 409 ? "conflict" : b.status == 404 && *b.field ? "not_found" : "";
    if (*kind) EXPECT_EQ(e["error"].value("kind", ""), kind) << r.body;
    else EXPECT_FALSE(e["error"].contains("kind")) << r.body;
    ++n;
  }
  EXPECT_EQ(fingerprint(), before);
  RecordProperty("bad_inputs", n);
}

TEST_F(RestApi, ASnapshotQueryRefusalIsWordedAsTheCommandLinesIs) {
  // One reader (read_snapshot_look) for the query and `hstsim snapshot`'s options.
  const std::pair<const char*, render::SnapshotLookText> cases[] = {
      {"width=20", {"20", std::nullopt, std::nullopt, std::nullopt}},
      {"theme=dark", {std::nullopt, std::nullopt, "dark", std::nullopt}},
      {"panels=pie", {std::nullopt, std::nullopt, std::nullopt, "pie"}},
  };
  for (const auto& [query, text] : cases) {
    std::vector<Error> expected;
    render::read_snapshot_look(text, expected);
    ASSERT_EQ(expected.size(), 1u) << query;
    const Reply r = request(port_, "GET", std::string("/api/snapshot.png?") + query);
    EXPECT_EQ(r.status, 400) << query;
    const json e = json::parse(r.body, nullptr, false);
    EXPECT_EQ(e["error"]["field"], expected[0].path) << r.body;
    EXPECT_EQ(e["error"]["message"], expected[0].message) << r.body;
  }
}

TEST_F(RestApi, OversizeBodyIs413AndChangesNothing) {
  const json before = fingerprint();
  const std::string big = "{\"name\":\"" + std::string(2 << 20, 'x') + "\"}";
  const Reply r = request(port_, "POST", "/api/scenario", big);
  EXPECT_EQ(r.status, 413);
  EXPECT_EQ(fingerprint(), before);
}

TEST_F(RestApi, StaticFilesStayInsideTheWebRoot) {
  Reply index = request(port_, "GET", "/");
  ASSERT_EQ(index.status, 200);
  EXPECT_EQ(index.headers["content-type"], "text/html; charset=utf-8");
  Reply js = request(port_, "GET", "/js/app.js?v=3#x");
  ASSERT_EQ(js.status, 200);
  EXPECT_EQ(js.headers["content-type"], "text/javascript; charset=utf-8");
  EXPECT_EQ(request(port_, "HEAD", "/js/app.js").status, 200);
  for (const char* target : {"/escape.txt", "/up/secret.txt", "/%2e%2e/secret.txt", "/js/%2E%2E/%2e%2e/secret.txt",
                             "/js/..%2f..%2fsecret.txt", "/nothing-here.css", "/js/", "/..%5csecret.txt"}) {
    const Reply r = request(port_, "GET", target);
    EXPECT_EQ(r.status, 404) << target;
    EXPECT_EQ(r.body.find("secret"), std::string::npos) << target;
    EXPECT_EQ(r.body.find("outside"), std::string::npos) << target;
  }
  // Raw targets that a client library would normalise.
  const std::string raw = raw_exchange(port_, "GET /../../../etc/passwd HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_) +
                                                  "\r\nConnection: close\r\n\r\n");
  EXPECT_NE(raw.find("404"), std::string::npos);
  EXPECT_EQ(raw.find("root:"), std::string::npos);
  EXPECT_EQ(raw.find("passwd"), std::string::npos) << "a 404 must not echo the target";
  for (const char* target : {"/%00", "/a%zz", "/%"}) EXPECT_EQ(request(port_, "GET", target).status, 400) << target;
  EXPECT_EQ(request(port_, "POST", "/index.html", "{}").status, 405);
}

/// The answers in `raw`, one after another as a keep-alive connection carries them: each one's
/// status line and headers (names in lower case, a repeated name once per occurrence).
std::vector<std::multimap<std::string, std::string>> split_answers(const std::string& raw) {
  std::vector<std::multimap<std::string, std::string>> out;
  std::size_t at = 0;
  while (at < raw.size()) {
    const std::size_t end = raw.find("\r\n\r\n", at);
    if (end == std::string::npos) break;
    std::multimap<std::string, std::string> h;
    std::size_t line = raw.find("\r\n", at);
    h.emplace(":status", raw.substr(at, line - at));
    while (line < end) {
      const std::size_t next = raw.find("\r\n", line + 2);
      const std::string field = raw.substr(line + 2, next - line - 2);
      const std::size_t colon = field.find(':');
      std::string name = field.substr(0, colon);
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      h.emplace(name, field.substr(field.find_first_not_of(' ', colon + 1)));
      line = next;
    }
    const auto length = h.find("content-length");
    at = end + 4 + (length == h.end() ? 0 : std::stoul(length->second));
    out.push_back(std::move(h));
  }
  return out;
}

// The session keeps one response object for the life of a connection, with the headers every
// answer carries set once: each answer on a keep-alive connection carries those exactly once,
// and nothing of the answer before it (a file's Cache-Control, a 405's Allow, a HEAD's length).
TEST_F(RestApi, EachAnswerOnAConnectionCarriesTheCommonHeadersAndOnlyItsOwn) {
  const std::string host = "Host: 127.0.0.1:" + std::to_string(port_) + "\r\n";
  const std::string raw = raw_exchange(port_, "GET /js/app.js HTTP/1.1\r\n" + host + "\r\n" +
                                                  "PUT /api/state HTTP/1.1\r\n" + host + "Content-Length: 0\r\n\r\n" +
                                                  "HEAD /index.html HTTP/1.1\r\n" + host + "\r\n" +
                                                  "GET /api/health HTTP/1.1\r\n" + host + "Connection: close\r\n\r\n");
  const auto answers = split_answers(raw);
  ASSERT_EQ(answers.size(), 4u) << raw.substr(0, 400);
  const std::map<std::string, std::string> common = {
      {"server", "hstsim"},
      {"x-content-type-options", "nosniff"},
      {"referrer-policy", "no-referrer"},
      {"x-frame-options", "DENY"},
      {"content-security-policy",
       "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; connect-src 'self'"}};
  for (std::size_t i = 0; i < answers.size(); ++i)
    for (const auto& [name, value] : common) {
      EXPECT_EQ(answers[i].count(name), 1u) << "answer " << i << ": " << name;
      if (answers[i].count(name)) {
        EXPECT_EQ(answers[i].find(name)->second, value) << "answer " << i;
      }
    }
  EXPECT_EQ(answers[0].find(":status")->second, "HTTP/1.1 200 OK");
  EXPECT_EQ(answers[0].find("cache-control")->second, "no-cache");
  EXPECT_EQ(answers[0].find("content-type")->second, "text/javascript; charset=utf-8");
  EXPECT_EQ(answers[1].find(":status")->second, "HTTP/1.1 405 Method Not Allowed");
  EXPECT_EQ(answers[1].count("cache-control"), 0u);
  EXPECT_EQ(answers[1].find("allow")->second, "GET");
  EXPECT_EQ(answers[1].find("content-type")->second, "application/json");
  EXPECT_EQ(answers[2].find(":status")->second, "HTTP/1.1 200 OK");
  EXPECT_EQ(answers[2].count("allow"), 0u);
  EXPECT_EQ(answers[2].find("content-type")->second, "text/html; charset=utf-8");
  EXPECT_EQ(answers[3].find(":status")->second, "HTTP/1.1 200 OK");
  EXPECT_EQ(answers[3].count("cache-control"), 0u);
  EXPECT_EQ(answers[3].count("allow"), 0u);
  EXPECT_EQ(answers[3].find("connection")->second, "close");
  EXPECT_EQ(answers[3].find("content-type")->second, "application/json");
  EXPECT_EQ(answers[3].count("content-length"), 1u);
}

TEST_F(RestApi, HostAndOriginAreChecked) {
  EXPECT_EQ(request(port_, "GET", "/api/state", "", {{"Host", "evil.example:" + std::to_string(port_)}}).status, 403);
  EXPECT_EQ(request(port_, "GET", "/api/state", "", {{"Host", "evil.example"}}).status, 403);  // any port: ProxyHeaders
  EXPECT_EQ(request(port_, "GET", "/api/state", "", {{"Host", "localhost:" + std::to_string(port_)}}).status, 200);
  const json before = fingerprint();
  EXPECT_EQ(post("/api/control", {{"action", "start"}}, {{"Origin", "http://evil.example"}}).status, 403);
  EXPECT_EQ(fingerprint(), before);
  EXPECT_EQ(post("/api/control", {{"action", "pause"}}, {{"Origin", "http://127.0.0.1:" + std::to_string(port_)}}).status, 200);
}

// A connection keeps the Host it was allowed, and a request on it with another Host is judged
// afresh: refused, and the connection closed.
TEST_F(RestApi, HostIsCheckedOnEveryRequestOfAConnection) {
  const std::string port = std::to_string(port_);
  const std::string raw = raw_exchange(port_, "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1:" + port + "\r\n\r\n" +
                                                  "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1:" + port + "\r\n\r\n" +
                                                  "GET /api/health HTTP/1.1\r\nHost: evil.example:" + port + "\r\n\r\n" +
                                                  "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1:" + port + "\r\n\r\n");
  std::vector<std::string> statuses;
  for (std::size_t at = raw.find("HTTP/1.1 "); at != std::string::npos; at = raw.find("HTTP/1.1 ", at + 1))
    statuses.push_back(raw.substr(at + 9, 3));
  EXPECT_EQ(statuses, (std::vector<std::string>{"200", "200", "403"})) << raw;
}

// Requests counted per route and status as they are answered, however they alternate on one
// connection (a connection keeps the series of its last answer).
TEST_F(RestApi, MetricsCountEachRouteAndStatusOnOneConnection) {
  const std::string host = "Host: 127.0.0.1:" + std::to_string(port_) + "\r\n\r\n";
  const std::string state = "GET /api/state HTTP/1.1\r\n" + host, health = "GET /api/health HTTP/1.1\r\n" + host,
                    missing = "GET /api/nothing HTTP/1.1\r\n" + host;
  const std::string raw = raw_exchange(port_, state + state + health + state + missing + missing + state + health +
                                                  "GET /api/health HTTP/1.1\r\nConnection: close\r\n" + host);
  std::size_t answers = 0;
  for (std::size_t at = raw.find("HTTP/1.1 "); at != std::string::npos; at = raw.find("HTTP/1.1 ", at + 1)) ++answers;
  ASSERT_EQ(answers, 9u) << raw;
  const std::string m = request(port_, "GET", "/metrics").body;
  const auto count = [&m](const std::string& route, const std::string& code) {
    const std::string series = "hstsim_http_requests_total{code=\"" + code + "\",route=\"" + route + "\"} ";
    const std::size_t at = m.find(series);
    return at == std::string::npos ? std::string("none") : m.substr(at + series.size(), m.find('\n', at) - at - series.size());
  };
  EXPECT_EQ(count("GET /api/state", "200"), "4") << m;
  EXPECT_EQ(count("GET /api/health", "200"), "3") << m;
  EXPECT_EQ(count("unknown", "404"), "2") << m;
}

TEST_F(RestApi, MalformedHttpIs400AndHugeHeadersAre431) {
  const std::string r = raw_exchange(port_, "BLAH\r\n\r\n");
  EXPECT_EQ(r.rfind("HTTP/1.1 400 ", 0), 0u) << r.substr(0, 80);
  const std::string huge_header =
      raw_exchange(port_, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + std::string(40000, 'a') + "\r\n\r\n");
  EXPECT_EQ(huge_header.rfind("HTTP/1.1 431 ", 0), 0u) << huge_header.substr(0, 80);
  EXPECT_EQ(request(port_, "GET", "/api/health").status, 200) << "and the server goes on";
}

// Every documented path and method answers with one of its documented status codes, using the
// documented example bodies. (That the answers' bodies match the document's schemas is the
// openapi_conformance test; that the route table and the document list the same routes is
// RouteTable.TableAndOpenApiDocumentListTheSameRoutes.)
TEST_F(RestApi, EveryDocumentedCallAnswersADocumentedStatus) {
  const json doc = get_json("/api/openapi.json");
  ASSERT_EQ(doc["openapi"].get<std::string>().substr(0, 2), "3.");
  int walked = 0;
  for (const auto& [path, item] : doc["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      std::string target = path;
      // (Built by concatenation: GCC 12 warns falsely, -Wrestrict, on std::string::replace here.)
      if (const auto brace = target.find("{id}"); brace != std::string::npos)
        target = target.substr(0, brace) + "1" + target.substr(brace + 4);
      std::string body;
      if (op.contains("requestBody")) {
        const json& content = op["requestBody"]["content"]["application/json"];
        ASSERT_TRUE(content.contains("example")) << method << " " << path << " needs an example";
        body = content["example"].dump();
      }
      std::string m = method;
      std::transform(m.begin(), m.end(), m.begin(), ::toupper);
      const Reply r = request(port_, m, target, body);
      const std::string code = std::to_string(r.status);
      EXPECT_TRUE(op["responses"].contains(code)) << m << " " << target << " answered " << code << ": " << r.body;
      ++walked;
    }
  }
  EXPECT_GE(walked, 18);
}

class TokenApi : public ServerFixture {
 protected:
  void SetUp() override {
    ServerFixture::SetUp();
    http::ServerOptions o = options();
    o.token = "s3cret";
    start(o);
  }
};

TEST_F(TokenApi, StateChangingCallsNeedTheToken) {
  EXPECT_EQ(request(port_, "GET", "/api/state").status, 200);  // reads stay open
  EXPECT_EQ(post("/api/control", {{"action", "start"}}).status, 401);
  EXPECT_EQ(post("/api/control", {{"action", "start"}}, {{"Authorization", "Bearer wrong"}}).status, 401);
  EXPECT_EQ(post("/api/control", {{"action", "start"}}, {{"Authorization", "s3cret"}}).status, 401);
  EXPECT_EQ(request(port_, "DELETE", "/api/faults/1").status, 401);
  EXPECT_FALSE(get_json("/api/state")["running"].get<bool>());
  EXPECT_EQ(post("/api/control", {{"action", "start"}}, {{"Authorization", "Bearer s3cret"}}).status, 200);
  WsClient no(port_);
  EXPECT_FALSE(no.connected());
  EXPECT_EQ(no.refusal_status(), 401);
  WsClient yes(port_, "/ws?token=s3cret");
  EXPECT_TRUE(yes.connected());
}

}  // namespace
}  // namespace hstsim::testing_client
