// Loading a scenario with its line, its comparison and the overrides (load_scenario_request):
// the one reading behind hstsim run, snapshot, serve, batch and POST /api/scenario. That the
// CLI and the REST API then print and answer its refusals alike is tests/server's
// (scenario_refusal_test.cpp).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <variant>
#include <vector>

#include "server/codec/api_codec.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/codec/scenario_request.hpp"

namespace {

using namespace hstsim;
using nlohmann::json;

json paper_case2() { return codec::scenario_json_from_text(std::string(codec::preset_text("paper-case2"))); }

/// Every error of a refused request as "path: message" lines (none: it loaded).
std::vector<std::string> refusal_of(const codec::ScenarioRequest& request) {
  std::vector<std::string> out;
  try {
    (void)codec::load_scenario_request(request);
  } catch (const Refusal& e) {
    for (const Error& err : e.errors()) out.push_back(to_string(err));
  }
  return out;
}

TEST(ScenarioRequest, APresetByNameIsTheScenarioAlone) {
  codec::ScenarioRequest request;
  request.source = std::string("paper-case2");
  const codec::LoadedScenario loaded = codec::load_scenario_request(request);
  EXPECT_EQ(loaded.scenario, codec::load_scenario("paper-case2"));
  EXPECT_TRUE(loaded.compare.empty());
  const std::vector<codec::ComparedRun> runs = codec::runs_of(loaded);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs.front().name, "");
  EXPECT_EQ(runs.front().scenario, loaded.scenario);
}

TEST(ScenarioRequest, TheCommandLineListMakesAComparisonOverTheBase) {
  codec::ScenarioRequest request;
  request.source = std::string("paper-case2");
  request.compare = {"adaptive", "pid"};
  request.overrides.dt = 0.002;
  const codec::LoadedScenario loaded = codec::load_scenario_request(request);
  ASSERT_EQ(loaded.compare.size(), 2u);
  EXPECT_EQ(loaded.compare[0].name, "adaptive");
  EXPECT_EQ(loaded.compare[1].name, "pid");
  EXPECT_EQ(loaded.compare[1].scenario.controller.kind, ControllerKind::pid);
  // The overrides reach every run and the base they share.
  EXPECT_EQ(loaded.scenario.dt, 0.002);
  for (const codec::ComparedRun& r : loaded.compare) EXPECT_EQ(r.scenario.dt, 0.002) << r.name;
  EXPECT_EQ(codec::runs_of(loaded), loaded.compare);
}

TEST(ScenarioRequest, AnOverrideIsNamedByItsFlagAndInAComparisonByItsRun) {
  codec::ScenarioRequest alone;
  alone.source = std::string("paper-case2");
  alone.overrides.dt = -1.0;
  EXPECT_EQ(refusal_of(alone), std::vector<std::string>{"--dt: must be > 0"});

  codec::ScenarioRequest compared = alone;
  compared.compare = {"adaptive", "pid"};
  EXPECT_EQ(refusal_of(compared), (std::vector<std::string>{"--dt: must be > 0 (run adaptive)", "--dt: must be > 0 (run pid)"}));
}

TEST(ScenarioRequest, AComparisonRefusesTheControllerOverride) {
  codec::ScenarioRequest request;
  request.source = std::string("paper-case2");
  request.compare = {"pid"};
  request.overrides.controller = "pid";
  EXPECT_EQ(refusal_of(request), std::vector<std::string>{
                                     "--controller: a comparison runs the controllers it lists; name them with --compare instead"});
}

TEST(ScenarioRequest, ALineFilesMistakesAreNamedByTheFlag) {
  codec::ScenarioRequest request;
  request.line_file = "no-such-line.csv";
  EXPECT_EQ(refusal_of(request),
            std::vector<std::string>{"--line: no-such-line.csv: cannot be read: No such file or directory"});
}

TEST(ScenarioRequest, AnUnknownSourceIsNamedAsTheScenario) {
  codec::ScenarioRequest request;
  request.source = std::string("paper-case9");
  const std::vector<std::string> refused = refusal_of(request);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused.front().rfind("scenario: \"paper-case9\" is neither a readable file nor a preset (", 0), 0u) << refused.front();
}

// POST /api/scenario is the request of its body: the same load, the same refusal.
TEST(ScenarioRequest, TheRestBodyLoadsAsTheRequestOfItsObject) {
  json body = paper_case2();
  body["compare"] = json::array({"adaptive", {{"name", "soft"}, {"switching", {{"kind", "sat"}, {"eps", 1e-3}}}}});
  codec::ScenarioRequest request;
  request.source = body;
  const auto answered_load = std::get<runtime::LoadScenario>(codec::scenario_from_body(body));
  const codec::LoadedScenario loaded = codec::load_scenario_request(request);
  EXPECT_EQ(answered_load.scenario, loaded.scenario);
  EXPECT_EQ(answered_load.compare, loaded.compare);
  ASSERT_EQ(loaded.compare.size(), 2u);

  json bad = paper_case2();
  bad["duration"] = -1;
  bad["compare"] = {"pid", "lqr"};  // the base's mistakes come first, by their own names
  request.source = bad;
  std::vector<std::string> answered;
  try {
    (void)codec::scenario_from_body(bad);
  } catch (const Refusal& e) {
    for (const Error& err : e.errors()) answered.push_back(to_string(err));
  }
  EXPECT_FALSE(answered.empty());
  EXPECT_EQ(answered, refusal_of(request));
}

}  // namespace
