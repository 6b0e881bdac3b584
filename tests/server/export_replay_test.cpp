// A live session, driven over REST with faults and gain changes at arbitrary step boundaries,
// exported with GET /api/session/scenario and replayed headless by `hstsim run`: the replay's
// trace.csv and the live /api/trace?format=csv have the same header, and every row they share is
// the same text, every column to the last printed digit (shortest round-trip doubles).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

/// CSV rows keyed by their t cell.
std::map<std::string, std::string> rows_by_time(const std::string& csv, std::string& header) {
  std::map<std::string, std::string> rows;
  std::stringstream ss(csv);
  std::string line;
  std::getline(ss, header);
  while (std::getline(ss, line)) rows[line.substr(0, line.find(','))] = line;
  return rows;
}

class ExportReplay : public ServerFixture {};

TEST_F(ExportReplay, ReplaysBitForBit) {
  start();
  auto ok = [&](const Reply& r) { ASSERT_TRUE(r.status == 200 || r.status == 201) << r.body; };
  ok(post("/api/control", {{"action", "step"}, {"steps", 123457}}));
  ok(post("/api/faults", {{"motor", 5}, {"force", json::array({{{"const", 1.5e5}}})}}));
  ok(post("/api/speed", {{"factor", 1000}}));
  ok(post("/api/control", {{"action", "start"}}));
  std::this_thread::sleep_for(150ms);  // live, paced steps: the next command lands where it lands
  ok(post("/api/gains", {{"r2", 2.5}, {"gamma_xi", 9e6}}));
  ok(post("/api/faults", {{"motor", 9}, {"lock_in_place", true}, {"at", 500}}));
  std::this_thread::sleep_for(150ms);
  ok(post("/api/control", {{"action", "pause"}}));
  ok(request(port_, "DELETE", "/api/faults/4"));
  ok(post("/api/control", {{"action", "step"}, {"steps", 400000}}));
  const double t_end = get_json("/api/state")["t"];
  ASSERT_GT(t_end, 520.0);
  ASSERT_LT(t_end, 1000.0);

  const Reply exported = request(port_, "GET", "/api/session/scenario");
  ASSERT_EQ(exported.status, 200);
  ASSERT_EQ(json::parse(exported.body)["schedule"].size(), 4u);
  const std::filesystem::path file = base_ / "session.json", out = base_ / "replay";
  std::ofstream(file) << exported.body;
  const std::string cmd = std::string(HSTSIM_BIN) + " run --quiet --scenario " + file.string() + " --duration 1000 --out " + out.string();
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;

  std::ifstream tf(out / "trace.csv");
  std::stringstream trace;
  trace << tf.rdbuf();
  std::string trace_header, live_header;
  auto replay = rows_by_time(trace.str(), trace_header);
  // The raw part of the history: its last 10 minutes (older parts are min/max envelopes).
  const std::string window = "from=" + std::to_string(t_end - 590) + "&to=" + std::to_string(t_end) + "&max_points=1000000";
  ASSERT_FALSE(get_json("/api/trace?" + window)["envelope"].get<bool>());
  const Reply live_csv = request(port_, "GET", "/api/trace?format=csv&" + window);
  ASSERT_EQ(live_csv.status, 200);
  auto live = rows_by_time(live_csv.body, live_header);
  // One column set, one writer: the same header, xi0 and xi1 last.
  EXPECT_EQ(live_header, trace_header);
  EXPECT_EQ(live_header.rfind("t,x,v,xm,vm,e,ev,F,nu0,", 0), 0u) << live_header;
  EXPECT_EQ(split(live_header).size(), 21u) << live_header;

  // V2 alone may differ in its last digits: the Lyapunov monitor fits the failed force on the
  // basis at each segment rebuild, over instants that start at the rebuild, and the live
  // injection of a pending fault rebuilds at its command's time while the replay applies it at
  // its start. Every other column is the same text.
  const std::vector<std::string> names = split(live_header);
  const std::size_t v2 = std::find(names.begin(), names.end(), "V2") - names.begin();
  ASSERT_LT(v2, names.size());
  std::size_t compared = 0;
  for (const auto& [t, row] : live) {
    auto it = replay.find(t);
    if (it == replay.end()) continue;  // the live history is at 100 Hz, the trace at 10 Hz
    const std::vector<std::string> a = split(row), b = split(it->second);
    ASSERT_EQ(a.size(), names.size()) << row;
    ASSERT_EQ(b.size(), names.size()) << it->second;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (k == v2 && a[k] != b[k]) {
        EXPECT_NEAR(std::stod(a[k]), std::stod(b[k]), 1e-12 * std::abs(std::stod(b[k]))) << "V2 at t = " << t;
        continue;
      }
      ASSERT_EQ(a[k], b[k]) << names[k] << " at t = " << t;
    }
    ++compared;
  }
  EXPECT_GT(compared, 5000u);
}

}  // namespace
}  // namespace hstsim::testing_client
