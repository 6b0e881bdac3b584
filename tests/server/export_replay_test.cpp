// A live session, driven over REST with faults and gain changes at arbitrary step boundaries,
// exported with GET /api/session/scenario and replayed headless by `hstsim run`: the replay's
// trace.csv and the live history have the same header, and every row they share is the same text,
// every column to the last printed digit (shortest round-trip doubles); the live CSV export is that
// replay, byte for byte, at any length.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "server/codec/csv_fields.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/codec/trace_csv.hpp"
#include "server/codec/trace_mat.hpp"
#include "tests/lib/mat_read.hpp"
#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

using codec::split_csv_line;

/// CSV rows keyed by their t cell.
std::map<std::string, std::string> rows_by_time(const std::string& csv, std::string& header) {
  std::map<std::string, std::string> rows;
  std::stringstream ss(csv);
  std::string line;
  std::getline(ss, header);
  while (std::getline(ss, line)) rows[line.substr(0, line.find(','))] = line;
  return rows;
}

/// Compares the rows of `live` with those of `replay` at the same times, column by column as
/// text; returns how many were compared. `all`: every live row must have its replayed one.
/// V2 alone may differ in its last digits: the Lyapunov monitor fits the failed force on the
/// basis at each segment rebuild, over instants that start at the rebuild, and the live
/// injection of a pending fault rebuilds at its command's time while the replay applies it at
/// its start. Every other column is the same text.
std::size_t expect_same_rows(const std::map<std::string, std::string>& live,
                             const std::map<std::string, std::string>& replay, const std::string& header, bool all) {
  const std::vector<std::string> names = split_csv_line(header);
  const std::size_t v2 = std::find(names.begin(), names.end(), "V2") - names.begin();
  EXPECT_LT(v2, names.size());
  std::size_t compared = 0;
  for (const auto& [t, row] : live) {
    auto it = replay.find(t);
    if (it == replay.end()) {
      EXPECT_FALSE(all) << "no replayed row at t = " << t;
      if (all) return compared;
      continue;
    }
    const std::vector<std::string> a = split_csv_line(row), b = split_csv_line(it->second);
    EXPECT_EQ(a.size(), names.size()) << row;
    EXPECT_EQ(b.size(), names.size()) << it->second;
    if (a.size() != names.size() || b.size() != names.size()) return compared;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (k == v2 && a[k] != b[k]) {
        EXPECT_NEAR(std::stod(a[k]), std::stod(b[k]), 1e-12 * std::abs(std::stod(b[k]))) << "V2 at t = " << t;
        continue;
      }
      EXPECT_EQ(a[k], b[k]) << names[k] << " at t = " << t;
      if (a[k] != b[k]) return compared;
    }
    ++compared;
  }
  return compared;
}

class ExportReplay : public ServerFixture {
 protected:
  /// `hstsim run` on `session` with `extra` options; its trace.csv.
  std::string run_trace(const std::string& session, const std::string& extra) {
    const std::filesystem::path file = base_ / "session.json", out = base_ / "replay";
    std::ofstream(file) << session;
    const std::string cmd = std::string(HSTSIM_BIN) + " run --quiet --scenario " + file.string() + " --out " + out.string() + extra;
    const int st = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
    std::ifstream tf(out / "trace.csv");
    std::stringstream trace;
    trace << tf.rdbuf();
    return trace.str();
  }
};

/// The first `rows` lines of `text` after its header, with the header.
std::string head_lines(const std::string& text, std::size_t lines) {
  std::size_t pos = 0;
  for (std::size_t i = 0; i < lines && pos != std::string::npos; ++i) {
    pos = text.find('\n', pos);
    if (pos != std::string::npos) ++pos;
  }
  return pos == std::string::npos ? text : text.substr(0, pos);
}

std::size_t line_count(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

// Issue 15's case: paper-case3 with a loss of effectiveness, a gain change, a lock-in-place and a
// repair, run live past the 10-minute raw window. A CSV of the whole run is a replay of the
// session: byte for byte `hstsim run` on the exported session, on the output grid and at every
// 10th step, and the raw history's rows where it still has them. (The CSV used to be read from the
// history, whose part older than 10 minutes is min/max envelopes: rows that never happened.)
TEST_F(ExportReplay, CsvOfTheWholeRunIsTheReplay) {
  start(options(), nullptr, "paper-case3");
  auto ok = [&](const Reply& r) { ASSERT_TRUE(r.status == 200 || r.status == 201) << r.body; };
  ok(post("/api/control", {{"action", "step"}, {"steps", 150003}}));
  ok(post("/api/faults", {{"motor", 2}, {"effectiveness", 0.4}}));
  ok(post("/api/control", {{"action", "step"}, {"steps", 69041}}));
  ok(post("/api/gains", {{"r2", 2.5}}));
  ok(post("/api/speed", {{"factor", 1000}}));
  ok(post("/api/control", {{"action", "start"}}));
  std::this_thread::sleep_for(100ms);  // live, paced steps: the next commands land where they land
  ok(post("/api/faults", {{"motor", 6}, {"lock_in_place", true}}));
  std::this_thread::sleep_for(100ms);
  ok(post("/api/control", {{"action", "pause"}}));
  const json faults = get_json("/api/faults");
  ASSERT_FALSE(faults.empty());
  ok(request(port_, "DELETE", "/api/faults/" + std::to_string(faults.back()["id"].get<int>())));
  ok(post("/api/control", {{"action", "step"}, {"steps", 809000 - get_json("/api/state")["steps"].get<std::int64_t>()}}));
  const double t_end = get_json("/api/state")["t"];
  ASSERT_GT(t_end, 700.0);  // past the raw window: the history's start is envelopes
  ASSERT_TRUE(get_json("/api/trace?max_points=1000000")["envelope"].get<bool>());

  const Reply exported = request(port_, "GET", "/api/session/scenario");
  ASSERT_EQ(exported.status, 200);
  ASSERT_EQ(json::parse(exported.body)["schedule"].size(), 4u) << exported.body;

  // The dashboard's link: the output grid (0.1 s), from t = 0 to where the run stands.
  const Reply csv = request(port_, "GET", "/api/trace?format=csv&max_points=1000000");
  ASSERT_EQ(csv.status, 200) << csv.body;
  const std::size_t rows = line_count(csv.body) - 1;
  EXPECT_EQ(rows, static_cast<std::size_t>(std::floor(t_end * 10 + 1e-6)) + 1);
  EXPECT_EQ(csv.body, head_lines(run_trace(exported.body, ""), rows + 1));

  // Every 10th step (100 Hz, the raw history's rate): the same as hstsim run --every-steps 10.
  const Reply fine = request(port_, "GET", "/api/trace?format=csv&every_steps=10&from=0");
  ASSERT_EQ(fine.status, 200) << fine.body;
  const std::size_t fine_rows = line_count(fine.body) - 1;
  EXPECT_EQ(fine_rows, static_cast<std::size_t>(std::floor(t_end * 100 + 1e-6)) + 1);
  const std::string fine_run = run_trace(exported.body, " --every-steps 10");
  EXPECT_EQ(fine.body, head_lines(fine_run, fine_rows + 1));

  // And the raw history where it has rows: each of them is an export row, to the last digit (V2
  // aside: the live monitor refits the failed force at a live injection's instant, see above).
  std::string header, raw_header;
  auto exported_rows = rows_by_time(fine.body, header);
  const runtime::HistoryColumns raw = runner_->history(t_end - 590, t_end, 1000000);
  ASSERT_FALSE(raw.envelope);
  auto raw_rows = rows_by_time(codec::history_to_csv(raw), raw_header);
  ASSERT_EQ(raw_header, header);
  const std::size_t compared = expect_same_rows(raw_rows, exported_rows, header, true);
  EXPECT_GT(compared, 50000u);

  // A range: the rows of [from, to] and nothing else.
  const Reply part = request(port_, "GET", "/api/trace?format=csv&from=219&to=219.1&every_steps=1");
  ASSERT_EQ(part.status, 200) << part.body;
  EXPECT_EQ(line_count(part.body), 1u + 101u);
  std::string part_header;
  for (const auto& [t, row] : rows_by_time(part.body, part_header)) {
    EXPECT_GE(std::stod(t), 219.0);
    EXPECT_LE(std::stod(t), 219.1);
  }
}

// A session on a line (issue 13), loaded over REST by the line's file name in the server's lines
// directory, with a fault injected live: the export carries the line inline and replays it bit
// for bit, as the CSV export is that replay byte for byte.
TEST_F(ExportReplay, ALineSessionReplaysBitForBit) {
  http::ServerOptions o = options();
  o.lines_dir = std::string(HSTSIM_SOURCE_DIR) + "/assets/lines";
  start(o);
  auto ok = [&](const Reply& r) { ASSERT_TRUE(r.status == 200 || r.status == 201) << r.body; };
  const json lines = get_json("/api/lines")["lines"];
  std::vector<std::string> files;
  for (const json& l : lines) files.push_back(l["file"]);
  EXPECT_EQ(files, (std::vector<std::string>{"neustadt-bergheim.csv", "neustadt-bergheim.json"}));
  EXPECT_EQ(lines[0]["stations"].size(), 3u);

  std::ifstream in(o.lines_dir + "/neustadt-bergheim-motor-failure-freeze.scenario.json");
  json scenario = json::parse(in);
  scenario["line"] = "../lines/neustadt-bergheim.json";  // a path: refused, by field
  const Reply refused = post("/api/scenario", scenario);
  EXPECT_EQ(refused.status, 400);
  EXPECT_EQ(json::parse(refused.body)["error"]["field"], "line") << refused.body;
  scenario["line"] = "neustadt-bergheim.csv";
  ok(post("/api/scenario", scenario));

  const json state = get_json("/api/state");
  ASSERT_TRUE(state["line"].is_object()) << state.dump();
  EXPECT_EQ(state["line"]["sections"]["from"].size(), 20u);
  EXPECT_EQ(state["line"]["sections"]["speed_limit"][0], 160 / 3.6);
  EXPECT_EQ(state["line"]["stations"][1]["position"], 47500.0);

  ok(post("/api/control", {{"action", "step"}, {"steps", 300007}}));
  ok(post("/api/faults", {{"motor", 5}, {"effectiveness", 0.5}}));
  ok(post("/api/control", {{"action", "step"}, {"steps", 60011}}));
  const Reply exported = request(port_, "GET", "/api/session/scenario");
  ASSERT_EQ(exported.status, 200);
  const json session = json::parse(exported.body);
  EXPECT_TRUE(session["line"].is_object());
  EXPECT_FALSE(session.contains("reference"));
  EXPECT_EQ(codec::scenario_from_text(exported.body), runner_->export_session());

  const Reply csv = request(port_, "GET", "/api/trace?format=csv&max_points=1000000");
  ASSERT_EQ(csv.status, 200) << csv.body;
  const std::size_t rows = line_count(csv.body) - 1;
  EXPECT_EQ(rows, 3601u);  // 0 .. 360.0 s at 0.1 s
  EXPECT_EQ(csv.body, head_lines(run_trace(exported.body, ""), rows + 1));
}

// The WebSocket's scenario op names a line as POST /api/scenario does: a file of the lines
// directory by its name, a path refused at "line", the state afterwards on the named line.
TEST_F(ExportReplay, TheWebSocketScenarioOpNamesALineOfTheLinesDirectory) {
  http::ServerOptions o = options();
  o.lines_dir = std::string(HSTSIM_SOURCE_DIR) + "/assets/lines";
  start(o);
  std::ifstream in(o.lines_dir + "/neustadt-bergheim-motor-failure-freeze.scenario.json");
  json scenario = json::parse(in);
  WsClient ws(port_);
  ASSERT_TRUE(ws.connected());
  // The answer to message `id`: its ack or its error, past the stream around it.
  auto answer = [&](int id) {
    for (int i = 0; i < 200; ++i) {
      auto m = ws.recv(10s);
      if (!m) break;
      const json j = json::parse(*m);
      if ((j["type"] == "ack" || j["type"] == "error") && j["id"] == id) return j;
    }
    return json();
  };
  scenario["line"] = "../lines/neustadt-bergheim.json";
  ws.send(json{{"type", "command"}, {"id", 1}, {"op", "scenario"}, {"scenario", scenario}}.dump());
  const json refused = answer(1);
  ASSERT_EQ(refused["type"], "error") << refused.dump();
  EXPECT_EQ(refused["error"]["field"], "line") << refused.dump();
  EXPECT_NE(get_json("/api/state")["scenario"], scenario["name"]) << "a refused load changes nothing";
  scenario["line"] = "neustadt-bergheim.csv";
  ws.send(json{{"type", "command"}, {"id", 2}, {"op", "scenario"}, {"scenario", scenario}}.dump());
  const json ack = answer(2);
  ASSERT_EQ(ack["type"], "ack") << ack.dump();
  const json state = get_json("/api/state");
  EXPECT_EQ(state["scenario"], scenario["name"]);
  ASSERT_TRUE(state["line"].is_object()) << state.dump();
  EXPECT_EQ(state["line"]["sections"]["from"].size(), 20u);
  EXPECT_EQ(state["line"]["stations"][1]["position"], 47500.0);
}

TEST_F(ExportReplay, RefusesWhatItCannotExportExactly) {
  start();
  auto ok = [&](const Reply& r) { ASSERT_TRUE(r.status == 200 || r.status == 201) << r.body; };
  ok(post("/api/control", {{"action", "step"}, {"steps", 20000}}));
  const json before = fingerprint();
  const std::pair<std::string, std::string> cases[] = {
      {"/api/trace?format=csv&every_steps=0", "every_steps"},
      {"/api/trace?format=csv&every_steps=1.5", "every_steps"},
      {"/api/trace?every_steps=10", "every_steps"},  // JSON is the history
      {"/api/trace?format=csv&every_steps=1&max_points=1000", "every_steps"},  // 20001 rows, never thinned
      {"/api/trace?format=xlsx", "format"},
      {"/api/trace?format=mat&every_steps=1&max_points=1000", "every_steps"},  // the same bound for MAT
      {"/api/trace?format=mat&mat_version=7", "mat_version"},
      {"/api/trace?format=mat&mat_version=", "mat_version"},
      {"/api/trace?format=csv&mat_version=5", "mat_version"},  // MAT only
      {"/api/trace?mat_version=7.3", "mat_version"},
  };
  for (const auto& [target, field] : cases) {
    const Reply r = request(port_, "GET", target);
    EXPECT_EQ(r.status, 400) << target << ": " << r.body;
    const json body = json::parse(r.body, nullptr, false);
    EXPECT_EQ(body["error"].value("field", ""), field) << target << ": " << r.body;
  }
  EXPECT_EQ(fingerprint(), before);
  // Within the limit, the rows asked for.
  const Reply r = request(port_, "GET", "/api/trace?format=csv&every_steps=1&max_points=20001");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(line_count(r.body), 20002u);
}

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
  // The live run as it was recorded (the CSV answer is itself a replay): the raw history.
  const runtime::HistoryColumns raw = runner_->history(t_end - 590, t_end, 1000000);
  ASSERT_FALSE(raw.envelope);
  auto live = rows_by_time(codec::history_to_csv(raw), live_header);
  // One column set, one writer: the same header, xi0 and xi1 last.
  EXPECT_EQ(live_csv.body.substr(0, live_csv.body.find('\n')), trace_header);
  EXPECT_EQ(live_header, trace_header);
  EXPECT_EQ(live_header.rfind("t,x,v,xm,vm,e,ev,F,nu0,", 0), 0u) << live_header;
  EXPECT_EQ(split_csv_line(live_header).size(), 21u) << live_header;

  // The live history is at 100 Hz, the trace at 10 Hz: the rows they share.
  const std::size_t compared = expect_same_rows(live, replay, live_header, false);
  EXPECT_GT(compared, 5000u);
}

// GET /api/trace?format=mat is the same replay as format=csv: a session with a fault and a gain
// change, downloaded as MAT (v5, and v7.3 where this matio has HDF5) and as CSV over the same
// range, read back with matio's C API: every value of every column is its CSV cell, bit for bit.
TEST_F(ExportReplay, MatHoldsTheCsvsRows) {
  start(options(), nullptr, "paper-case3");
  auto ok = [&](const Reply& r) { ASSERT_TRUE(r.status == 200 || r.status == 201) << r.body; };
  ok(post("/api/control", {{"action", "step"}, {"steps", 20011}}));
  ok(post("/api/faults", {{"motor", 3}, {"effectiveness", 0.3}}));
  ok(post("/api/control", {{"action", "step"}, {"steps", 15007}}));
  ok(post("/api/gains", {{"r2", 2.5}}));
  ok(post("/api/control", {{"action", "step"}, {"steps", 10003}}));
  ASSERT_EQ(json::parse(request(port_, "GET", "/api/session/scenario").body)["schedule"].size(), 2u);

  std::vector<std::string> versions = {"5"};
  if (codec::mat_v73_available()) versions.push_back("7.3");
  else EXPECT_EQ(request(port_, "GET", "/api/trace?format=mat&mat_version=7.3").status, 400);
  for (const char* range : {"", "&every_steps=7&from=12.5&to=40.25"}) {
    const Reply csv = request(port_, "GET", std::string("/api/trace?format=csv") + range);
    ASSERT_EQ(csv.status, 200) << csv.body;
    const std::size_t rows = line_count(csv.body) - 1, columns = split_csv_line(csv.body.substr(0, csv.body.find('\n'))).size();
    ASSERT_GT(rows, 400u) << range;
    for (const std::string& version : versions) {
      const std::string what = std::string(range) + " v" + version;
      const std::string query = std::string("/api/trace?format=mat&mat_version=") + version + range;
      Reply mat = request(port_, "GET", version == "5" ? std::string("/api/trace?format=mat") + range : query);
      ASSERT_EQ(mat.status, 200) << what << ": " << mat.body;
      EXPECT_EQ(mat.headers["content-type"], "application/x-matlab-data") << what;
      EXPECT_EQ(mat.headers["content-disposition"], "attachment; filename=\"trace.mat\"") << what;
      const std::filesystem::path file = base_ / "trace.mat";
      std::ofstream(file, std::ios::binary) << mat.body;
      mat_t* m = Mat_Open(file.c_str(), MAT_ACC_RDONLY);
      ASSERT_NE(m, nullptr) << what;
      EXPECT_EQ(Mat_GetVersion(m), version == "5" ? MAT_FT_MAT5 : MAT_FT_MAT73) << what;
      std::size_t compared = 0;
      EXPECT_TRUE(testing_mat::mat_holds_trace_csv(m, csv.body, compared)) << what;
      EXPECT_EQ(compared, rows * columns) << what;
      matvar_t* meta = Mat_VarRead(m, "metadata");
      ASSERT_NE(meta, nullptr) << what;
      EXPECT_EQ(testing_mat::mat_text(Mat_VarGetStructFieldByName(meta, "scenario", 0)), "paper-case3");
      EXPECT_EQ(testing_mat::mat_text(Mat_VarGetStructFieldByName(meta, "spacing", 0)),
                *range ? "every 7 steps of dt = 0.001 s" : "output_every = 0.1 s") << what;
      Mat_VarFree(meta);
      Mat_Close(m);
    }
  }
}

}  // namespace
}  // namespace hstsim::testing_client
