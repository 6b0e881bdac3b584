// Controllers side by side in a campaign: every sample runs each compared controller on its own
// copy of the drawn scenario, one results row each, and each row is the row that controller gets
// when the same campaign runs it alone (--controller). The summary and worst/ per controller:
// campaign_summary_test.cpp.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "server/codec/scenario_codec.hpp"
#include "server/study/results_table.hpp"
#include "server/study/sample_runner.hpp"
#include "study_fixture.hpp"

namespace hstsim::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

CampaignSpec compare_spec(std::uint64_t samples = 6) {
  CampaignSpec s = test::small_spec(samples);
  s.compare = json::array({"adaptive", "fixed_gain", "pid"});
  return s;
}

/// Where the controller column is: after the sample number and the drawn values.
std::size_t controller_column(const Campaign& c) { return 1 + c.columns().size(); }

/// The rows of a sample, without its controller column, keyed by controller.
std::map<std::string, std::vector<std::string>> rows_by_controller(const std::string& rows, std::size_t controller) {
  std::map<std::string, std::vector<std::string>> out;
  std::size_t at = 0;
  while (at < rows.size()) {
    const std::size_t end = rows.find('\n', at);
    std::vector<std::string> f = split_csv_line(rows.substr(at, end - at));
    const std::string name = f.at(controller);
    f.erase(f.begin() + static_cast<long>(controller));
    out[name] = f;
    at = end + 1;
  }
  return out;
}

TEST(CampaignCompare, EachSampleRunsEveryControllerAsItRunsAlone) {
  const Campaign c(compare_spec());
  ASSERT_EQ(c.rows_per_sample(), 3u);
  EXPECT_EQ(c.compare_names(), (std::vector<std::string>{"adaptive", "fixed_gain", "pid"}));
  int invalid = 0;
  for (std::uint64_t i = 0; i < c.total(); ++i) {
    const SampleResult together = run_sample(c, i, [] { return false; });
    const auto rows = rows_by_controller(together.rows, controller_column(c));
    ASSERT_EQ(rows.size(), 3u) << together.rows;
    int failed = 0;
    for (const char* kind : {"adaptive", "fixed_gain", "pid"}) {
      CampaignSpec alone = test::small_spec(6);
      alone.controller = kind;
      const Campaign by_itself(alone);
      const SampleResult one = run_sample(by_itself, i, [] { return false; });
      const auto row = rows_by_controller(one.rows, controller_column(by_itself));
      ASSERT_EQ(row.count(kind), 1u);
      EXPECT_EQ(rows.at(kind), row.at(kind)) << "sample " << i << ", " << kind;
      failed += one.failed;
      if (row.at(kind).at(controller_column(c)) == "invalid") ++invalid;  // status follows controller
    }
    EXPECT_EQ(together.failed, failed) << "sample " << i;
  }
  // The fixture draws motor 17 of 16 now and then: an invalid sample is invalid for each controller.
  EXPECT_EQ(invalid % 3, 0);
}

TEST(CampaignCompare, ControllerObjectsWithNamesAreRunsOfTheirOwn) {
  CampaignSpec s = compare_spec();
  s.compare = json::array({json{{"name", "sgn"}, {"switching", {{"kind", "sign"}}}}, json{{"name", "sat"}, {"switching", {{"kind", "sat"}}}}});
  const Campaign c(s);
  EXPECT_EQ(c.compare_names(), (std::vector<std::string>{"sgn", "sat"}));
  const auto runs = c.runs(c.scenario_json(c.draws(0)));
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_NE(codec::scenario_to_json(runs[0].scenario)["controller"], codec::scenario_to_json(runs[1].scenario)["controller"]);
}

TEST(CampaignCompare, MistakesAreNamedAndRefusedBeforeAnythingRuns) {
  CampaignSpec s = compare_spec();
  s.controller = "pid";
  try {
    (void)Campaign(s);
    FAIL() << "--controller with a comparison was accepted";
  } catch (const Refusal& e) {
    EXPECT_EQ(e.errors().front().path, "--controller");
  }
  s = compare_spec();
  s.compare = json::array({"adaptive", json{{"name", "x"}, {"no_such_field", 1}}});
  try {
    (void)Campaign(s);
    FAIL() << "an unknown controller field was accepted";
  } catch (const Refusal& e) {
    EXPECT_NE(e.errors().front().path.find("compare[1]"), std::string::npos) << to_string(e.errors().front());
  }
}

TEST(CampaignCompare, TheListTravelsThroughCampaignJson) {
  const CampaignSpec s = compare_spec();
  const CampaignSpec back = campaign_spec_from_json(campaign_spec_to_json(s, 6), "");
  EXPECT_EQ(back, s);
}

}  // namespace
}  // namespace hstsim::study
