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

// The ride's figures sit beside the tracking ones; without a line the stops are an empty list
// and their worst figures null in the file.
TEST(RunReport, HoldsTheEnergyComfortAndStops) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 50.0;
  sc.train.traction_efficiency = 0.8;
  sc.train.regen_efficiency = 0.5;
  const runtime::HeadlessRun run = runtime::run_headless(sc, [](const Simulation&) {});
  const nlohmann::json j = nlohmann::json::parse(run_report_to_json(sc, run, 0.5).dump());
  EXPECT_GT(j["traction_energy_kwh"].get<double>(), 0.0);
  EXPECT_EQ(j["traction_energy_kwh"].get<double>(), run.metrics.traction_energy_kwh);
  EXPECT_DOUBLE_EQ(j["energy_drawn_kwh"].get<double>(), run.metrics.traction_energy_kwh / 0.8);
  EXPECT_DOUBLE_EQ(j["energy_returned_kwh"].get<double>(), run.metrics.braking_energy_kwh * 0.5);
  EXPECT_EQ(j["max_abs_jerk"].get<double>(), run.metrics.max_abs_jerk);
  EXPECT_GT(j["distance_km"].get<double>(), 0.0);
  EXPECT_TRUE(j["stations"].is_array() && j["stations"].empty());
  EXPECT_TRUE(j["worst_delay_s"].is_null());
  EXPECT_TRUE(j["worst_stop_error_m"].is_null());
  EXPECT_EQ(j["stations_missed"], 0);
}

// Paper case 1 starts 0.55 m behind: with a 10 kN limit per motor the law is at it for the first
// seconds. The report gives the time in total and per motor; motor 3 fails (dead) at 1 s, and
// from then on it no longer counts.
TEST(RunReport, TimeSpentAtTheEffortCurves) {
  Scenario sc = fixtures::paper_case(1);
  sc.duration = 5.0;
  sc.train.traction.max_force = 1.0e4;
  sc.train.traction.power = 5.0e5;
  FaultSpec dead;
  dead.motor = 3;
  dead.from = 1.0;
  sc.faults = {dead};
  const runtime::HeadlessRun run = runtime::run_headless(sc, [](const Simulation&) {});
  const nlohmann::json j = run_report_to_json(sc, run, 0.5);
  // By hand: the steps that end saturated, all of them and those up to the failure.
  double by_hand = 0, before_failure = 0;
  Simulation sim(sc);
  while (!sim.done()) {
    sim.step();
    if (sim.point().saturated == 0) continue;
    by_hand += sim.last_step();
    if (sim.time() < 1.0 - 1e-9) before_failure += sim.last_step();  // at 1 s the motor has failed
  }
  ASSERT_GT(before_failure, 0.0);
  ASSERT_GT(by_hand, before_failure + 0.1) << "saturated after the failure too, or the test means little";
  const double total = j["saturated_s"].get<double>();
  EXPECT_NEAR(total, by_hand, 1e-9);
  ASSERT_EQ(j["saturated_s_per_motor"].size(), 16u);
  EXPECT_EQ(j["saturated_s_per_motor"][0].get<double>(), total);
  EXPECT_NEAR(j["saturated_s_per_motor"][2].get<double>(), before_failure, 1e-9);
  // Without limits: zero, every motor.
  const runtime::HeadlessRun free = runtime::run_headless(fixtures::paper_case(1), [](const Simulation&) {}, {.until = 5.0});
  const nlohmann::json jf = run_report_to_json(sc, free, 0.5);
  EXPECT_EQ(jf["saturated_s"].get<double>(), 0.0);
  for (const auto& m : jf["saturated_s_per_motor"]) EXPECT_EQ(m.get<double>(), 0.0);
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
  runtime::RunnerEvent refused;
  refused.kind = "command_error";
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
