// Controllers side by side in `hstsim serve` (issue 12), over real sockets: a comparison loaded
// over REST, each run's state, history, trace and stream; the session export read back into the
// very runs the server steps, each replaying to the bit what the live history holds.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "server/codec/comparison.hpp"
#include "server/codec/csv_fields.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server_fixture.hpp"
#include "tests/lib/columns_read.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

const json kThree = {"adaptive", "fixed_gain", "pid"};

class CompareSession : public ServerFixture {
 protected:
  void load_three() {
    const Reply r = post("/api/scenario", {{"preset", "paper-case2"}, {"compare", kThree}});
    ASSERT_EQ(r.status, 200) << r.body;
  }
  void step(long n) { ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", n}}).status, 200); }
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST_F(CompareSession, StateNamesEveryRunWithItsStatusSampleAndMetricsSoFar) {
  start();
  const json single = get_json("/api/state");
  ASSERT_EQ(single["runs"].size(), 1u) << "one run is a session of one run";
  EXPECT_EQ(single["runs"][0]["name"], "");
  EXPECT_EQ(single["runs"][0]["status"], single["status"]);
  const auto first_epoch = single["epoch"].get<std::uint64_t>();
  EXPECT_GE(first_epoch, 1u);
  load_three();
  step(20000);
  const json state = get_json("/api/state");
  ASSERT_EQ(state["runs"].size(), 3u) << state.dump();
  EXPECT_GT(state["epoch"].get<std::uint64_t>(), first_epoch) << "a load is a new epoch";
  std::set<std::string> single_keys, compared_keys;
  for (const auto& [k, v] : single["runs"][0].items()) single_keys.insert(k);
  for (const auto& [k, v] : state["runs"][0].items()) compared_keys.insert(k);
  EXPECT_EQ(single_keys, compared_keys) << "a single run is described as a compared one is";
  std::vector<std::string> names, kinds;
  for (const json& r : state["runs"]) {
    names.push_back(r["name"]);
    kinds.push_back(r["controller"]);
    EXPECT_EQ(r["status"], "ok");
    EXPECT_EQ(r["steps"], state["steps"]);
    EXPECT_EQ(r["sample"]["t"], state["t"]);
    EXPECT_GT(r["metrics"]["rms_e"].get<double>(), 0.0);
    EXPECT_GT(r["metrics"]["max_abs_F"].get<double>(), 0.0);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"adaptive", "fixed_gain", "pid"}));
  EXPECT_EQ(kinds, names);
  // The primary's fields are the first run's.
  EXPECT_EQ(state["runs"][0]["sample"]["e"], state["sample"]["e"]);
  EXPECT_NE(state["runs"][1]["sample"]["e"], state["sample"]["e"]);
  EXPECT_EQ(state["gains"]["r2"], 2.0);
}

// A plugin law runs in the process with its rights: the server opens no library a client names,
// even one that exists and would load (the pid example of this build), alone or compared.
TEST_F(CompareSession, APluginControllerFromAClientIsRefused) {
  start();
  json scenario = json::parse(std::string(codec::preset_text("paper-case2")));
  scenario["controller"] = {{"kind", "plugin"}, {"plugin", {{"library", PID_PLUGIN}}}};
  Reply r = post("/api/scenario", scenario);
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(json::parse(r.body)["error"]["field"], "controller.plugin.library") << r.body;
  EXPECT_NE(r.body.find("opens none"), std::string::npos) << r.body;
  r = post("/api/scenario", {{"preset", "paper-case2"}, {"compare", {"adaptive", std::string("plugin:") + PID_PLUGIN}}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(json::parse(r.body)["error"]["field"], "controller.plugin.library") << r.body;
  EXPECT_EQ(get_json("/api/state")["runs"].size(), 1u);
  EXPECT_EQ(get_json("/api/state")["runs"][0]["name"], "");
}

TEST_F(CompareSession, MistakesInTheCompareListAreNamedAndChangeNothing) {
  start();
  Reply r = post("/api/scenario", {{"preset", "paper-case2"}, {"compare", {"adaptive", "pdi"}}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(json::parse(r.body)["error"]["field"], "compare[1]") << r.body;
  r = post("/api/scenario", {{"preset", "paper-case2"}, {"compare", json::array()}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(json::parse(r.body)["error"]["field"], "compare") << r.body;
  r = post("/api/scenario", {{"preset", "paper-case2"}, {"compare", {"pid", "pid"}}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(json::parse(r.body)["error"]["field"], "compare[1]") << r.body;
  EXPECT_EQ(get_json("/api/state")["runs"].size(), 1u);
  // The trace of a run the session does not compare.
  r = request(port_, "GET", "/api/trace?run=pid");
  EXPECT_EQ(r.status, 404);
  EXPECT_EQ(json::parse(r.body)["error"]["field"], "run") << r.body;
  load_three();
  r = request(port_, "GET", "/api/trace?run=pdi");
  EXPECT_EQ(r.status, 404);
  EXPECT_EQ(json::parse(r.body)["error"]["message"], "no compared run \"pdi\" (adaptive, fixed_gain, pid)") << r.body;
}

// runs=all: {"epoch", "runs": [every run]}, each run exactly what ?run=NAME gives of it (less the
// epoch), over a range too; a single run is the same with its one run. Its mistakes are named
// and change nothing.
TEST_F(CompareSession, EveryRunsTraceComesInOneAnswerEachAsItsOwn) {
  start();
  json plain = get_json("/api/trace?runs=all");
  ASSERT_EQ(plain["runs"].size(), 1u);
  json one = get_json("/api/trace");
  EXPECT_EQ(one["epoch"], plain["epoch"]);
  EXPECT_EQ(one["name"], "");
  one.erase("epoch");
  EXPECT_EQ(plain["runs"][0], one);

  load_three();
  step(25000);
  for (const std::string range : {"", "&from=10.5&to=20&max_points=300"}) {
    const json all = get_json("/api/trace?runs=all" + range);
    ASSERT_EQ(all["runs"].size(), 3u) << range;
    EXPECT_GT(all["epoch"].get<std::uint64_t>(), plain["epoch"].get<std::uint64_t>());
    std::vector<std::string> names;
    for (const json& r : all["runs"]) names.push_back(r["name"]);
    EXPECT_EQ(names, (std::vector<std::string>{"adaptive", "fixed_gain", "pid"}));
    std::set<std::string> distinct;
    for (std::size_t i = 0; i < names.size(); ++i) {
      const json& got = all["runs"][i];
      json alone = get_json("/api/trace?run=" + names[i] + range);
      EXPECT_EQ(alone["epoch"], all["epoch"]);
      alone.erase("epoch");
      EXPECT_EQ(got, alone) << names[i] << range;
      EXPECT_GT(got["points"].get<int>(), 10) << names[i] << range;
      distinct.insert(got["e"].dump());
    }
    EXPECT_EQ(distinct.size(), 3u) << "the runs differ" << range;
  }

  for (const auto& [query, message] : std::vector<std::pair<std::string, std::string>>{
           {"runs=some", "must be all (or leave it out and name one run with run)"},
           {"runs=all&run=pid", "is every run: leave out run, or leave out runs"},
           {"runs=all&format=csv", "applies to format=json only; a CSV or MAT file is one run, named with run"}}) {
    const Reply r = request(port_, "GET", "/api/trace?" + query);
    EXPECT_EQ(r.status, 400) << query;
    const json e = json::parse(r.body)["error"];
    EXPECT_EQ(e["field"], "runs") << query;
    EXPECT_EQ(e["message"], message) << query;
  }
  EXPECT_EQ(get_json("/api/state")["runs"].size(), 3u);
}

TEST_F(CompareSession, AGainUpdateGoesToTheLawsThatReadItAndIsRefusedWhenNoneDoes) {
  start();
  ASSERT_EQ(post("/api/scenario", {{"preset", "paper-case2"}, {"compare", {"fixed_gain", "pid"}}}).status, 200);
  step(1000);
  Reply r = post("/api/gains", {{"gamma_rho", 3e4}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(json::parse(r.body)["error"]["field"], "gamma_rho") << r.body;
  r = post("/api/gains", {{"kp", 5e5}});
  ASSERT_EQ(r.status, 200) << r.body;
  const json events = get_json("/api/events")["events"];
  std::vector<std::string> took;
  for (const json& e : events)
    if (e["kind"] == "gains") took.push_back(e["run"]);
  EXPECT_EQ(took, std::vector<std::string>{"pid"});
}

// Live: a fault and a gain change between steps; then the session export. Read back, it is
// exactly the runs the server steps; each run's CSV trace (its replay alone) has, at every row,
// the live history's values of that run to the bit; the three differ.
TEST_F(CompareSession, TheExportIsEveryRunAndEachRunsTraceIsItsLiveHistory) {
  start();
  load_three();
  step(30011);
  ASSERT_EQ(post("/api/faults", {{"motor", 3}, {"effectiveness", 0.3}}).status, 201);
  step(12345);
  ASSERT_EQ(post("/api/gains", {{"r2", 2.5}, {"kd", 9e5}}).status, 200);
  step(20000);

  const Reply exported = request(port_, "GET", "/api/session/scenario");
  ASSERT_EQ(exported.status, 200);
  EXPECT_NE(exported.headers.at("content-disposition").find("paper-case2-session.json"), std::string::npos);
  const json session = json::parse(exported.body);
  ASSERT_EQ(session["compare"].size(), 3u);
  const auto runs = codec::compared_runs_from_json(session);
  ASSERT_TRUE(runs);
  const runtime::SimRunner::RecordedSession live = runner_->export_recorded_session();
  ASSERT_EQ(runs->size(), live.compare.size());
  for (std::size_t i = 0; i < runs->size(); ++i) {
    EXPECT_EQ((*runs)[i].name, live.compare[i].name);
    EXPECT_TRUE((*runs)[i].scenario == live.compare[i].scenario) << (*runs)[i].name << " read back differs";
    EXPECT_EQ((*runs)[i].scenario.schedule.size(), 2u);
  }
  // GET /api/scenario: the runs as loaded, without the session's commands.
  const json loaded = get_json("/api/scenario");
  ASSERT_EQ(loaded["compare"].size(), 3u);
  EXPECT_EQ(loaded["schedule"], json::array());

  std::set<std::string> distinct;
  for (const std::string name : {"adaptive", "fixed_gain", "pid"}) {
    const Reply csv = request(port_, "GET", "/api/trace?format=csv&every_steps=1&run=" + name);
    ASSERT_EQ(csv.status, 200) << csv.body;
    EXPECT_NE(csv.headers.at("content-disposition").find("trace-" + name + ".csv"), std::string::npos);
    distinct.insert(csv.body);
    // The live history of the run, every raw row: a shortest round-trip JSON number each.
    const json h = get_json("/api/trace?max_points=1000000&run=" + name);
    ASSERT_FALSE(h["envelope"].get<bool>());
    std::map<double, std::size_t> row_at;
    for (std::size_t i = 0; i < h["t"].size(); ++i) row_at[h["t"][i].get<double>()] = i;
    std::stringstream in(csv.body);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = codec::split_csv_line(line);
    std::size_t compared = 0, replayed = 0;
    while (std::getline(in, line)) {
      ++replayed;
      const std::vector<std::string> cells = codec::split_csv_line(line);
      // The CSV prints t on the step grid (trace_csv.hpp), the JSON every double in full.
      const double t = std::stod(cells[0]);
      const auto it = row_at.lower_bound(t - 1e-9);
      if (it == row_at.end() || it->first > t + 1e-9) continue;
      for (std::size_t k = 1; k < header.size(); ++k) {
        if (header[k] == "V2" || !h.contains(header[k])) continue;
        const json& v = h[header[k]][it->second];
        if (v.is_null()) continue;
        ASSERT_TRUE(same_bits(std::stod(cells[k]), v.get<double>()))
            << name << ": " << header[k] << " at t = " << cells[0] << ": replay " << cells[k] << ", live " << v.dump();
      }
      ++compared;
    }
    // The replay has every step; each of the live history's rows is one of them.
    EXPECT_EQ(compared, h["t"].size()) << name;
    EXPECT_GT(replayed, compared);
    EXPECT_GT(compared, 6000u) << name;  // 62 s at 100 Hz
  }
  EXPECT_EQ(distinct.size(), 3u) << "three different runs";
}

TEST_F(CompareSession, TheStreamCarriesEveryRunInBothEncodings) {
  start();
  load_three();
  step(3000);
  WsClient js(port_);
  WsClient bin(port_, "/ws", {{"Sec-WebSocket-Protocol", "hstsim.binary.v1"}});
  ASSERT_TRUE(js.connected() && bin.connected());

  // JSON: the hello's state names the runs and its epoch; then one history of every run.
  const json hello = json::parse(*js.recv());
  ASSERT_EQ(hello["state"]["runs"].size(), 3u);
  EXPECT_EQ(hello["epoch"], hello["state"]["epoch"]);
  const json history = json::parse(*js.recv());
  EXPECT_EQ(history["type"], "history");
  EXPECT_EQ(history["epoch"], hello["epoch"]);
  ASSERT_EQ(history["runs"].size(), 3u);
  const json &h0 = history["runs"][0], &h1 = history["runs"][1], &h2 = history["runs"][2];
  EXPECT_EQ(h0["name"], "adaptive");
  EXPECT_EQ(h1["name"], "fixed_gain");
  EXPECT_EQ(h2["name"], "pid");
  EXPECT_EQ(h1["t"], h0["t"]);
  EXPECT_NE(h1["e"], h0["e"]);

  // Compact: the same history, in parts, each part of one run ("K.t" ...).
  ASSERT_EQ(json::parse(*bin.recv())["type"], "hello");
  std::map<std::size_t, std::size_t> rows;
  std::size_t parts = 0, seen = 0;
  while (parts == 0 || seen < parts) {
    auto m = bin.recv(10s);
    ASSERT_TRUE(m);
    if (!bin.last_binary()) continue;  // an event of the last tick
    const auto f = testing_columns::read_frame(*m);
    if (f.header["type"] == "samples") continue;  // live batches may come first
    ASSERT_EQ(f.header["type"], "history");
    EXPECT_EQ(f.header["epoch"], hello["epoch"]);
    EXPECT_EQ(f.header["part"], seen);
    parts = f.header["parts"];
    ++seen;
    for (std::size_t k = 0; k < 3; ++k)
      if (f.cols.count(std::to_string(k) + ".t")) rows[k] += f.cols.at(std::to_string(k) + ".t").size();
  }
  EXPECT_EQ(rows[0], h0["t"].size());
  EXPECT_EQ(rows[1], h1["t"].size());
  EXPECT_EQ(rows[2], h2["t"].size());

  ASSERT_EQ(post("/api/speed", {{"factor", 20}}).status, 200);
  ASSERT_EQ(post("/api/control", {{"action", "start"}}).status, 200);
  int js_batches = 0, bin_batches = 0;
  const auto end = std::chrono::steady_clock::now() + 20s;  // patience, not a rate
  while ((js_batches < 5 || bin_batches < 5) && std::chrono::steady_clock::now() < end) {
    if (js_batches < 5)
      if (auto m = js.recv(5s)) {
        const json j = json::parse(*m);
        if (j["type"] == "samples" && j["runs"][0]["t"].size() > 0) {
          ASSERT_EQ(j["runs"].size(), 3u) << m->substr(0, 200);
          EXPECT_EQ(j["epoch"], hello["epoch"]);
          EXPECT_EQ(j["runs"][0]["name"], "adaptive");
          EXPECT_EQ(j["runs"][1]["name"], "fixed_gain");
          EXPECT_EQ(j["runs"][2]["name"], "pid");
          for (const json& r : j["runs"]) {
            EXPECT_TRUE(r.contains("status") && r.contains("metrics")) << r.dump().substr(0, 200);
            for (const char* ch : {"x", "v", "e", "ev", "F", "mode"}) EXPECT_EQ(r[ch].size(), j["runs"][0]["t"].size()) << ch;
          }
          ++js_batches;
        }
      }
    if (bin_batches < 5)
      if (auto m = bin.recv(5s)) {
        if (!bin.last_binary()) continue;
        const auto f = testing_columns::read_frame(*m);
        if (f.header["type"] != "samples" || f.cols.at("0.t").empty()) continue;
        ASSERT_EQ(f.header["runs"].size(), 3u);
        EXPECT_EQ(f.header["runs"][1]["name"], "fixed_gain");
        EXPECT_EQ(f.header["runs"][2]["name"], "pid");
        for (const char* c : {"0.e", "1.e", "1.ev", "1.F", "2.e", "2.ev", "2.F"}) {
          ASSERT_TRUE(f.cols.count(c)) << c;
          EXPECT_EQ(f.cols.at(c).size(), f.cols.at("0.t").size());
          for (double v : f.cols.at(c)) EXPECT_TRUE(std::isfinite(v)) << c;
        }
        ++bin_batches;
      }
  }
  EXPECT_EQ(js_batches, 5);
  EXPECT_EQ(bin_batches, 5);
}

}  // namespace
}  // namespace hstsim::testing_client
