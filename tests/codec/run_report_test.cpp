// metrics.json of `hstsim run`, built directly from a headless run.

#include "server/codec/run_report.hpp"

#include <gtest/gtest.h>

#include "paper_cases.hpp"

namespace hstsim::codec {
namespace {

TEST(RunReport, HoldsTheMetricsTheStatusAndTheRate) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 5.0;
  sc.controller.kind = ControllerKind::fixed_gain;
  const runtime::HeadlessRun run = runtime::run_headless(sc, [](const Simulation&) {});
  const nlohmann::json j = run_report_to_json(sc, run, 0.5);
  EXPECT_EQ(j["scenario"], "paper-case2");
  EXPECT_EQ(j["controller"], "fixed_gain");
  EXPECT_EQ(j["status"], "finished");
  EXPECT_EQ(j["steps"], 5000);
  EXPECT_EQ(j["max_abs_e"].get<double>(), run.metrics.max_abs_e);
  EXPECT_EQ(j["rms_e"].get<double>(), run.metrics.rms_e);
  EXPECT_EQ(j["sim_time"].get<double>(), 5.0);
  EXPECT_EQ(j["wall_s"].get<double>(), 0.5);
  EXPECT_EQ(j["steps_per_second"].get<double>(), 10000.0);
  EXPECT_TRUE(j["refused_commands"].is_array() && j["refused_commands"].empty());
  EXPECT_FALSE(j.contains("diverged_at"));
  EXPECT_FALSE(j.contains("reason"));
}

TEST(RunReport, ADivergedRunSaysWhenAndWhy) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 5.0;
  sc.limits.max_abs_e = 0.1;
  const runtime::HeadlessRun run = runtime::run_headless(sc, [](const Simulation&) {});
  const nlohmann::json j = run_report_to_json(sc, run, 0.0);
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_EQ(j["diverged_at"].get<double>(), run.status.t);
  EXPECT_EQ(j["reason"], run.status.reason);
  EXPECT_EQ(j["steps_per_second"].get<double>(), 0.0) << "no rate from a zero wall time";
}

TEST(RunReport, RefusedCommandsCarryTheirTimeAndMessage) {
  runtime::HeadlessRun run;
  run.status.state = RunState::finished;
  SimEvent refused;
  refused.kind = SimEvent::Kind::command_error;
  refused.t = 3.0;
  refused.text = "schedule[0].id: fault 1 already ended";
  run.refused.push_back(refused);
  const nlohmann::json j = run_report_to_json(fixtures::paper_case(1), run, 1.0);
  ASSERT_EQ(j["refused_commands"].size(), 1u);
  EXPECT_EQ(j["refused_commands"][0]["t"].get<double>(), 3.0);
  EXPECT_EQ(j["refused_commands"][0]["message"], "schedule[0].id: fault 1 already ended");
}

}  // namespace
}  // namespace hstsim::codec
