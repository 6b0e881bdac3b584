// Scenarios on a line: the line inline or by name, its one base mode, its modes and reference
// made by apply_line, a round trip that gives the same Scenario, and the refusals by field.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "server/codec/line_codec.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::codec {
namespace {

using nlohmann::json;

const std::string kLines = std::string(HSTSIM_SOURCE_DIR) + "/assets/lines/";

json line_scenario() {
  json line = line_to_json(load_line_file(kLines + "neustadt-bergheim.json", "x.json"));
  return {{"name", "on a line"},
          {"train", {{"mass", 4e5}, {"motors", 16}, {"length", 200}}},
          {"modes", {{{"a", 0.01}, {"b", 1e-5}, {"c", 1.5e-6}}}},
          {"controller", {{"failure_compensation", true}}},
          {"line", line}};
}

std::string first_error(const json& j, const LineResolver& lines = {}) {
  try {
    scenario_from_json(j, lines);
  } catch (const Refusal& e) {
    return to_string(e.error());
  }
  return "(no error)";
}

TEST(LineScenario, TheLineMakesTheModesAndTheReference) {
  const Scenario sc = scenario_from_json(line_scenario());
  ASSERT_TRUE(sc.line);
  EXPECT_EQ(sc.train.length, 200);
  EXPECT_EQ(sc.line->base.a, 0.01);
  EXPECT_EQ(sc.line->base.c, 1.5e-6);
  const LineExpansion e = expand_line(*sc.line, sc.train);
  EXPECT_EQ(sc.modes, e.modes);
  EXPECT_EQ(sc.reference, e.reference);
  EXPECT_EQ(sc.duration, e.arrival_time + 60);  // left out: to the arrival and a minute
  EXPECT_EQ(sc.initial.x, sc.line->stations.front().position);
  json given = line_scenario();
  given["duration"] = 300;
  EXPECT_EQ(scenario_from_json(given).duration, 300);
}

TEST(LineScenario, WritingAndReadingBackGivesTheSameScenario) {
  const Scenario sc = scenario_from_json(line_scenario());
  const json written = scenario_to_json(sc);
  EXPECT_FALSE(written.contains("reference"));  // made from the line when read
  ASSERT_EQ(written["modes"].size(), 1u);       // the base, in force everywhere
  EXPECT_FALSE(written["modes"][0].contains("from"));
  EXPECT_EQ(written["line"], line_to_json(*sc.line));
  EXPECT_EQ(scenario_from_json(written), sc);
  EXPECT_EQ(scenario_from_text(written.dump(2)), sc);
}

TEST(LineScenario, ALineByNameIsReadByTheResolver) {
  json j = line_scenario();
  j["line"] = "neustadt-bergheim.csv";
  const Scenario by_name = scenario_from_json(j, lines_in_directory(kLines));
  EXPECT_EQ(by_name, scenario_from_json(line_scenario()));
  EXPECT_EQ(first_error(j), "line: a line by name is read by hstsim run (beside the scenario file) or hstsim serve (its lines "
                            "directory); here give the line inline");
  j["line"] = "../elsewhere/x.json";
  EXPECT_EQ(first_error(j, lines_in_directory(kLines)),
            "line: \"../elsewhere/x.json\": a line is named by its file name in the server's lines directory (GET "
            "/api/lines), without a directory");
  // A file's mistakes come back under "line", naming the file, the row and the field.
  const std::string dir = ::testing::TempDir();
  {
    std::ofstream f(dir + "/bad.csv");
    f << "kind,from_km,to_km,speed_limit_kmh,position_km,name\nsection,0,10,0,,\nstation,,,,0,A\nstation,,,,10,B\n";
  }
  j["line"] = "bad.csv";
  EXPECT_EQ(first_error(j, lines_beside(dir + "/scenario.json")), "line: " + (std::filesystem::path(dir) / "bad.csv").lexically_normal().string() + ":2: speed_limit_kmh: must be > 0");
}

TEST(LineScenario, RefusalsNameTheField) {
  json j = line_scenario();
  j["reference"] = {{"x0", 0}};
  EXPECT_EQ(first_error(j), "reference: a line scenario's reference is made from the line's speed limits and stops: remove reference");
  j = line_scenario();
  j["modes"].push_back({{"from", 100}});
  EXPECT_EQ(first_error(j), "modes: a line scenario gives at most one mode, the train on open, level, straight track (the line "
                            "makes the others)");
  j = line_scenario();
  j["modes"][0]["from"] = 0;
  EXPECT_EQ(first_error(j), "modes[0].from: a line scenario's mode is the train on open track, in force everywhere: remove from");
  j = line_scenario();
  j["modes"][0]["at_position"] = 10;
  EXPECT_EQ(first_error(j), "modes[0].at_position: a line scenario's mode is the train on open track, in force everywhere: remove "
                            "at_position");
  j = line_scenario();
  j["line"]["sections"][2]["speed_limit_kmh"] = 0;
  EXPECT_EQ(first_error(j), "line.sections[2].speed_limit_kmh: must be > 0");
  j = line_scenario();
  j["line"]["stations"][0]["platform"] = 1;
  EXPECT_EQ(first_error(j), "line.stations[0].platform: unknown field");
  j = line_scenario();
  j["line"] = 3;
  EXPECT_EQ(first_error(j), "line: expected an object, got a number");
}

// The two example scenarios of assets/lines: the same run but for the saturation remedy, the
// motor failing halfway to the terminus.
TEST(LineScenario, TheExampleScenariosDifferOnlyInTheRemedy) {
  const std::string base = kLines + "neustadt-bergheim-motor-failure-";
  Scenario none = load_scenario(base + "none.scenario.json");
  Scenario freeze = load_scenario(base + "freeze.scenario.json");
  ASSERT_TRUE(none.line);
  EXPECT_EQ(*none.line, load_line_file(kLines + "neustadt-bergheim.csv", "x.csv"));
  EXPECT_EQ(none.controller.anti_windup, AntiWindupKind::none);
  EXPECT_EQ(freeze.controller.anti_windup, AntiWindupKind::freeze);
  freeze.controller.anti_windup = AntiWindupKind::none;
  freeze.name = none.name;
  freeze.description = none.description;
  EXPECT_EQ(freeze, none);
  const double arrival = expand_line(*none.line, none.train).arrival_time;
  ASSERT_EQ(none.faults.size(), 1u);
  EXPECT_GT(none.faults[0].from, 0.4 * arrival);
  EXPECT_LT(none.faults[0].from, 0.6 * arrival);
  EXPECT_TRUE(none.train.traction.limited());
  EXPECT_TRUE(none.train.braking.limited());
}

}  // namespace
}  // namespace hstsim::codec
