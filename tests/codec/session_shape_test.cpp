// One shape on the wire for a session of runs[0..N): GET /api/state, a /ws batch, a /ws
// history, GET /api/trace?runs=all are a header with the load's epoch plus one object per run,
// and a single run (N = 1, named "") is the same shape as a comparison, key for key.

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "server/codec/api_codec.hpp"
#include "tests/codec/session_fixture.hpp"

namespace hstsim::codec {
namespace {

using nlohmann::json;
namespace ts = testing_session;

const std::vector<std::string> kSingle{""};
const std::vector<std::string> kCompared{"adaptive", "fixed_gain", "pid"};

std::set<std::string> keys(const json& j) {
  std::set<std::string> out;
  for (const auto& [k, v] : j.items()) out.insert(k);
  return out;
}

/// The answer's keys, and each run's, after checking that every run has the same ones.
std::pair<std::set<std::string>, std::set<std::string>> shape(const json& j, const std::vector<std::string>& names) {
  EXPECT_EQ(j["runs"].size(), names.size()) << j.dump().substr(0, 300);
  std::set<std::string> run;
  for (std::size_t k = 0; k < j["runs"].size(); ++k) {
    EXPECT_EQ(j["runs"][k]["name"], names[k]) << "run " << k << " in the order of the load";
    if (k == 0) run = keys(j["runs"][k]);
    EXPECT_EQ(keys(j["runs"][k]), run) << "run " << k << " has run 0's fields";
  }
  return {keys(j), run};
}

TEST(SessionShape, TheStateIsEveryRunWithTheLoadsEpochAndRunZerosFieldsAtTheTop) {
  const json single = state_to_json(ts::snapshot(ts::session(kSingle, 4)));
  const json compared = state_to_json(ts::snapshot(ts::session(kCompared, 5)));
  EXPECT_EQ(single["epoch"], 4);
  EXPECT_EQ(compared["epoch"], 5);
  EXPECT_EQ(shape(single, kSingle), shape(compared, kCompared));
  // Scripts written for one run read these; they are run 0's.
  for (const char* k : {"t", "status", "sample", "gains", "faults"}) EXPECT_TRUE(single.contains(k)) << k;
  EXPECT_EQ(compared["runs"][0]["status"], compared["status"]);
  EXPECT_EQ(single["runs"][0]["steps"], 100);
}

TEST(SessionShape, ABatchIsOneHeaderAndEveryRunsRowsAlikeForOneRunAndForSeveral) {
  const auto one = ts::session(kSingle, 9), three = ts::session(kCompared, 10);
  const json single = json::parse(batch_to_json(samples_message(ts::batch(one, 4), ts::snapshot(one), 1.0)));
  const json compared = json::parse(batch_to_json(samples_message(ts::batch(three, 4), ts::snapshot(three), 1.0)));
  EXPECT_EQ(single["epoch"], 9);
  EXPECT_EQ(compared["epoch"], 10);
  EXPECT_EQ(shape(single, kSingle), shape(compared, kCompared));
  EXPECT_FALSE(compared["state"].contains("runs")) << "the runs are the batch's, once";
  for (std::size_t k = 0; k < kCompared.size(); ++k) {
    const json& r = compared["runs"][k];
    ASSERT_EQ(r["t"].size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_DOUBLE_EQ(r["t"][i].get<double>(), 0.01 * static_cast<double>(i));
      EXPECT_NEAR(r["F"][i].get<double>(), ts::value(k, LightSample::F, i), 1e-3) << "run " << k << " row " << i;
    }
    EXPECT_EQ(r["xi2"].size(), 4u) << "every channel its controller fills, for every run";
  }
}

TEST(SessionShape, ABatchTakenAcrossALoadSendsNoRowsUnderTheNewLoadsRuns) {
  const auto old_load = ts::session(kCompared, 2), new_load = ts::session(kSingle, 3);
  const json j = json::parse(batch_to_json(samples_message(ts::batch(old_load, 4), ts::snapshot(new_load), 1.0)));
  EXPECT_EQ(j["epoch"], 3) << "the state's load";
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_EQ(j["runs"][0]["name"], "");
  EXPECT_EQ(j["runs"][0]["t"], json::array()) << "rows of the old load would pass for the new one's";
}

TEST(SessionShape, HistoriesAreEveryRunsTraceObjectNamedWithTheEpoch) {
  const auto one = ts::session(kSingle, 6), three = ts::session(kCompared, 8);
  const json all_single = json::parse(histories_to_json(ts::histories(one, {5}), 0));
  const json all_compared = json::parse(histories_to_json(ts::histories(three, {5, 3, 0}), 0));
  EXPECT_EQ(all_single["epoch"], 6);
  EXPECT_EQ(all_compared["epoch"], 8);
  EXPECT_EQ(shape(all_single, kSingle), shape(all_compared, kCompared));
  EXPECT_EQ(keys(all_compared), (std::set<std::string>{"epoch", "runs"}));
  EXPECT_EQ(all_compared["runs"][1]["points"], 3);
  EXPECT_EQ(all_compared["runs"][2]["t"], json::array());

  // The /ws history message is the same with its type.
  json message = json::parse(history_message(ts::histories(three, {5, 3, 0})));
  EXPECT_EQ(message["type"], "history");
  message.erase("type");
  EXPECT_EQ(shape(message, kCompared), shape(all_compared, kCompared));

  // One run asked for: that run's object of the same answer, at the top level, with the epoch.
  const runtime::SessionHistories h = ts::histories(three, {5, 3, 0});
  json run = json::parse(run_history_to_json({three, 1, h.runs[1].columns}, 0));
  EXPECT_EQ(run["epoch"], 8);
  run.erase("epoch");
  EXPECT_EQ(run, all_compared["runs"][1]);
}

}  // namespace
}  // namespace hstsim::codec
