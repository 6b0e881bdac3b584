// One vocabulary in the outputs: the same words for the same things in REST, the WebSocket
// stream, metrics.json and the event log.

#include <gtest/gtest.h>

#include "server/codec/api_codec.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/run_status.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::codec {
namespace {

TEST(Vocabulary, RunStatusIsSpelledOnceForRestAndMetricsJson) {
  for (RunState st : {RunState::running, RunState::finished, RunState::diverged}) {
    runtime::Snapshot snap;
    snap.status.state = st;
    runtime::HeadlessRun run;
    run.status.state = st;
    const std::string rest = state_to_json(snap)["status"];
    EXPECT_EQ(brief_state_json(snap)["status"], rest);
    EXPECT_EQ(run_report_to_json(Scenario{}, run, 1.0)["status"], rest);
    EXPECT_EQ(rest, run_status_name(st));
  }
  EXPECT_STREQ(run_status_name(RunState::running), "ok");  // the REST contract's word
}

// A fault's kind is spelled as the file format's key in REST's fault list and in events.
TEST(Vocabulary, FaultKindsAreTheFileFormatsKeys) {
  EXPECT_STREQ(fault_kind_name(FaultSpec::Kind::force), "force");
  EXPECT_STREQ(fault_kind_name(FaultSpec::Kind::effectiveness), "effectiveness");
  EXPECT_STREQ(fault_kind_name(FaultSpec::Kind::lock_in_place), "lock_in_place");
  FaultSpec lock;
  lock.kind = FaultSpec::Kind::lock_in_place;
  EXPECT_TRUE(fault_to_json(lock).contains(fault_kind_name(lock.kind)));
  runtime::FaultView view{lock};
  EXPECT_EQ(faults_to_json({view})[0]["kind"], "lock_in_place");
  runtime::RunnerEvent e;
  e.kind = "fault_start";
  e.fault_kind = lock.kind;
  EXPECT_EQ(event_to_json(e)["fault_kind"], "lock_in_place");
}

// The names a refusal lists after an unknown one (presets, lines, compared runs, CSV columns)
// are joined one way.
TEST(Vocabulary, KnownNamesAreListedWithCommas) {
  EXPECT_EQ(join_names(std::vector<std::string>{}), "");
  EXPECT_EQ(join_names(std::vector<std::string>{"pid"}), "pid");
  EXPECT_EQ(join_names(std::vector<std::string>{"adaptive", "fixed_gain", "pid"}), "adaptive, fixed_gain, pid");
  const char* const columns[] = {"kind", "from_km"};
  EXPECT_EQ(join_names(columns), "kind, from_km");
  try {
    scenario_from_body(nlohmann::json{{"preset", "paper-case9"}});
    FAIL() << "an unknown preset was taken";
  } catch (const Refusal& e) {
    EXPECT_EQ(e.path(), "preset");
    EXPECT_STREQ(e.what(), "unknown preset \"paper-case9\" (paper-case1, paper-case2, paper-case3, paper-case4, paper-case5-scaled, paper-case5)");
  }
}

}  // namespace
}  // namespace hstsim::codec
