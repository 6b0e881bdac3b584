// Controllers side by side: what a "compare" list (or --compare) turns into, and its mistakes.
// That each run's trajectory is the one it has alone is tests/cli's (the traces, byte for byte).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "server/codec/comparison.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/codec/scenario_codec.hpp"

namespace {

using namespace hstsim;
using nlohmann::json;

json paper_case2() { return codec::scenario_json_from_text(std::string(codec::preset_text("paper-case2"))); }

/// Every error of a refused comparison as "path: message" lines.
std::vector<std::string> errors_of(const json& j, const std::vector<std::string>& compare = {}) {
  std::vector<std::string> out;
  try {
    codec::compared_runs_from_json(j, compare);
  } catch (const Refusal& e) {
    for (const Error& err : e.errors()) out.push_back(to_string(err));
  }
  return out;
}

TEST(Comparison, AScenarioWithoutTheListIsNotAComparison) {
  EXPECT_FALSE(codec::compared_runs_from_json(paper_case2()).has_value());
}

TEST(Comparison, AKindIsTheScenarioWithOnlyItsControllerKindChanged) {
  json j = paper_case2();
  j["compare"] = {"adaptive", "fixed_gain", "pid"};
  const auto runs = codec::compared_runs_from_json(j);
  ASSERT_TRUE(runs);
  ASSERT_EQ(runs->size(), 3u);
  const char* names[] = {"adaptive", "fixed_gain", "pid"};
  const ControllerKind kinds[] = {ControllerKind::adaptive, ControllerKind::fixed_gain, ControllerKind::pid};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ((*runs)[i].name, names[i]);
    Scenario alone = codec::load_scenario("paper-case2");
    alone.controller.kind = kinds[i];  // what hstsim run --controller does
    EXPECT_EQ(codec::scenario_to_json((*runs)[i].scenario), codec::scenario_to_json(alone)) << names[i];
  }
}

TEST(Comparison, AnObjectIsMergedOverTheScenariosController) {
  json j = paper_case2();
  j["compare"] = json::array({"adaptive", {{"name", "adaptive-sat"}, {"switching", {{"kind", "sat"}, {"eps", 1e-3}}}},
                              {{"kind", "pid"}}});
  const auto runs = codec::compared_runs_from_json(j);
  ASSERT_TRUE(runs);
  ASSERT_EQ(runs->size(), 3u);
  EXPECT_EQ((*runs)[1].name, "adaptive-sat");
  EXPECT_EQ((*runs)[2].name, "pid") << "an object without a name is named after its kind";
  json expected = j;
  expected.erase("compare");
  expected["controller"]["switching"] = {{"kind", "sat"}, {"eps", 1e-3}};
  EXPECT_EQ(codec::scenario_to_json((*runs)[1].scenario), codec::scenario_to_json(codec::scenario_from_json(expected)));
  EXPECT_EQ(codec::scenario_to_json((*runs)[0].scenario), codec::scenario_to_json(codec::load_scenario("paper-case2")))
      << "the other entries keep the scenario's controller";
}

TEST(Comparison, TheCommandLineListReplacesTheFiles) {
  json j = paper_case2();
  j["compare"] = {"adaptive", "pid"};
  const auto runs = codec::compared_runs_from_json(j, {"fixed_gain"});
  ASSERT_TRUE(runs);
  ASSERT_EQ(runs->size(), 1u);
  EXPECT_EQ((*runs)[0].name, "fixed_gain");
  EXPECT_TRUE(codec::compared_runs_from_json(paper_case2(), {"pid", "adaptive"}).has_value());
}

TEST(Comparison, EveryMistakeIsNamedUnderItsEntry) {
  json j = paper_case2();
  j["compare"] = json::array({"adaptive", "pdi", {{"name", "neg"}, {"r2", -1.0}}, "adaptive", 7, {{"name", "a/b"}},
                              {{"name", "x"}, {"switching", {{"kind", "sad"}}}}});
  const std::vector<std::string> e = errors_of(j);
  ASSERT_EQ(e.size(), 6u) << ::testing::PrintToString(e);
  EXPECT_EQ(e[0].rfind("compare[1]: ", 0), 0u) << e[0];
  EXPECT_NE(e[0].find("pdi"), std::string::npos) << e[0];
  EXPECT_EQ(e[1].rfind("compare[2].r2: ", 0), 0u) << e[1];
  EXPECT_EQ(e[2].rfind("compare[3]: \"adaptive\" names two runs", 0), 0u) << e[2];
  EXPECT_EQ(e[3].rfind("compare[4]: expected a controller kind or an object", 0), 0u) << e[3];
  EXPECT_EQ(e[4].rfind("compare[5].name: \"a/b\" cannot name a run", 0), 0u) << e[4];
  EXPECT_EQ(e[5].rfind("compare[6].switching.kind: ", 0), 0u) << e[5];

  json empty = paper_case2();
  empty["compare"] = json::array();
  ASSERT_EQ(errors_of(empty).size(), 1u);
  EXPECT_EQ(errors_of(empty)[0].rfind("compare: must list at least one controller", 0), 0u);
  json bad_base = paper_case2();
  bad_base["compare"] = {"pid"};
  bad_base["dt"] = -1.0;
  ASSERT_EQ(errors_of(bad_base).size(), 1u);
  EXPECT_EQ(errors_of(bad_base)[0].rfind("dt: ", 0), 0u) << "the scenario's own mistakes under their own names";
}

TEST(Comparison, OneControllerReadersRefuseTheListByName) {
  json j = paper_case2();
  j["compare"] = {"adaptive", "pid"};
  try {
    codec::scenario_from_json(j);
    FAIL() << "accepted";
  } catch (const Refusal& e) {
    ASSERT_EQ(e.errors().size(), 1u) << "named once, not also as an unknown field";
    EXPECT_EQ(e.path(), "compare");
    EXPECT_NE(std::string(e.what()).find("hstsim run"), std::string::npos) << e.what();
  }
}

// The session export of a comparison reads back into exactly its runs, whatever each entry
// changed: a bound the base sets and a run derives, a projection, a basis, a scaled gain.
TEST(Comparison, AComparisonWrittenOutReadsBackIntoTheSameRuns) {
  json j = paper_case2();
  j["controller"]["bounds"] = {{"mass_max", 5e5}, {"delta0", 1e4}};
  j["controller"]["projection"] = {{"rho_min", 0.0}, {"rho_max", 1e-5}, {"rho_knu_min", 0.0}, {"rho_knu_max", 10.0}};
  j["compare"] = json::array({"adaptive",
                              {{"name", "derived"}, {"bounds", {{"mass_max", nullptr}}}, {"projection", nullptr}},
                              {{"name", "sat"}, {"switching", {{"kind", "sat"}, {"eps", 2e-3}}}, {"gains", {{"rho", 123.0}}}},
                              "pid"});
  const auto runs = codec::compared_runs_from_json(j);
  ASSERT_TRUE(runs);
  ASSERT_FALSE((*runs)[1].scenario.controller.mass_max.has_value());
  ASSERT_FALSE((*runs)[1].scenario.controller.projection.has_value());
  json base_json = j;
  base_json.erase("compare");
  const Scenario base = codec::scenario_from_json(base_json);
  const json written = codec::comparison_to_json(base, *runs);
  ASSERT_EQ(written["compare"].size(), 4u);
  const auto back = codec::compared_runs_from_json(written);
  ASSERT_TRUE(back);
  ASSERT_EQ(back->size(), runs->size());
  for (std::size_t i = 0; i < runs->size(); ++i) {
    EXPECT_EQ((*back)[i].name, (*runs)[i].name);
    EXPECT_TRUE((*back)[i].scenario == (*runs)[i].scenario) << (*runs)[i].name;
  }
  // And the base scenario itself, without its list.
  json written_base = written;
  written_base.erase("compare");
  EXPECT_TRUE(codec::scenario_from_json(written_base) == base);
}

}  // namespace
