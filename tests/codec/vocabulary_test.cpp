// One vocabulary in the outputs: the same words for the same things in REST, the WebSocket
// stream, metrics.json and the event log.

#include <gtest/gtest.h>

#include "server/codec/api_codec.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/run_status.hpp"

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

}  // namespace
}  // namespace hstsim::codec
