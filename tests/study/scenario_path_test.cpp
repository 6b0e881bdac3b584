// Field paths: the syntax the codec's messages use, and refusals that say what is there instead.

#include <gtest/gtest.h>

#include "server/codec/json_reader.hpp"
#include "server/study/campaign_spec.hpp"
#include "server/study/scenario_path.hpp"

namespace hstsim::study {
namespace {

using nlohmann::json;

std::string refusal(const std::string& path) {
  try {
    json doc = base_scenario_json("paper-case2");
    field_at(doc, parse_scenario_path(path, "w"), path, "w");
  } catch (const Refusal& e) {
    EXPECT_EQ(e.path(), "w");
    return e.what();
  }
  return "found";
}

TEST(ScenarioPath, KeysAndIndicesInTheCodecsSpelling) {
  const auto steps = parse_scenario_path("faults[1].force[1].sine.amp", "w");
  ASSERT_EQ(steps.size(), 6u);
  EXPECT_EQ(steps[0].key, "faults");
  EXPECT_EQ(steps[1].key, "");
  EXPECT_EQ(steps[1].index, 1u);
  EXPECT_EQ(steps[3].index, 1u);
  EXPECT_EQ(steps[5].key, "amp");
  json doc = base_scenario_json("paper-case2");
  EXPECT_EQ(field_at(doc, steps, "p", "w"), 200000.0);
  EXPECT_EQ(field_at(doc, parse_scenario_path("controller.switching.kind", "w"), "p", "w"), "sign");
  EXPECT_EQ(field_at(doc, parse_scenario_path("initial.estimate_ratio", "w"), "p", "w"), 0.8);
}

TEST(ScenarioPath, BadSyntaxIsRefused) {
  for (const char* bad : {"", "[0]", "faults..from", "faults[", "faults[x]", "faults[]", "fault-s", "faults[0]from", ".a"}) {
    EXPECT_THROW(parse_scenario_path(bad, "w"), Refusal) << bad;
  }
}

TEST(ScenarioPath, AMissingFieldOrIndexNamesWhatIsThere) {
  EXPECT_NE(refusal("faults[3].from").find("faults[3] does not exist: faults has 3 entries (0..2)"), std::string::npos);
  EXPECT_NE(refusal("controller.gain").find("no such field in controller; controller has anti_windup, basis,"), std::string::npos);
  EXPECT_NE(refusal("trian.mass").find("no such field; the scenario has"), std::string::npos);
  EXPECT_NE(refusal("duration[0]").find("duration is not a list"), std::string::npos);
  EXPECT_NE(refusal("faults.from").find("faults has no fields"), std::string::npos);
  EXPECT_EQ(refusal("disturbance[1].signal[0].exp_rise.amp"), "found");
}

}  // namespace
}  // namespace hstsim::study
