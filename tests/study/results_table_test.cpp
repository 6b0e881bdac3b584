// results.csv rows: every metric of metrics.json has its column (or is left out on purpose),
// quoting round-trips, and a sample's rows are what its runs gave.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/runtime/headless_run.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/study/campaign.hpp"
#include "server/study/results_table.hpp"
#include "server/study/sample_runner.hpp"
#include "study_fixture.hpp"

namespace hstsim::study {
namespace {

using nlohmann::json;

bool listed(const std::string& key) {
  const auto& m = result_metric_columns();
  const auto& x = result_excluded_report_keys();
  return std::find(m.begin(), m.end(), key) != m.end() || std::find(x.begin(), x.end(), key) != x.end();
}

TEST(ResultsTable, EveryKeyOfMetricsJsonIsAColumnOrLeftOutOnPurpose) {
  // A diverged run with a refused command: the report with every key it can have.
  Scenario sc = codec::load_scenario("paper-case2");
  sc.duration = 5.0;
  sc.limits.max_abs_e = 0.1;
  runtime::HeadlessRun run = runtime::run_headless(sc, [](const Simulation&) {});
  runtime::RunnerEvent refused;
  refused.kind = "command_error";
  refused.t = 0.5;
  refused.text = "schedule[0].id: fault 1 already ended";
  run.refused.push_back(refused);
  const json report = codec::run_report_to_json(sc, run, 0.1);
  ASSERT_TRUE(report.contains("diverged_at"));
  for (auto& [key, value] : report.items()) EXPECT_TRUE(listed(key)) << "metrics.json's " << key << " has no column";
  const auto& x = result_excluded_report_keys();
  for (const std::string& key : result_metric_columns())
    EXPECT_TRUE(report.contains(key) || key == "diverged_at") << key;
  EXPECT_TRUE(std::find(x.begin(), x.end(), "wall_s") != x.end());  // machine time would make campaigns differ
}

TEST(ResultsTable, QuotedFieldsRoundTrip) {
  for (const std::string s : {"plain", "a, b", "say \"hi\"", " lead", "", "\"", ",,"}) {
    const std::string line = "1," + csv_field(s) + ",x";
    const std::vector<std::string> f = split_csv_line(line);
    ASSERT_EQ(f.size(), 3u) << line;
    EXPECT_EQ(f[1], s) << line;
  }
  EXPECT_EQ(csv_field("two\nlines"), "two lines");
  EXPECT_THROW(split_csv_line("1,\"open"), std::runtime_error);
}

TEST(ResultsTable, TheColumnKindsFollowTheHeaderAndTheDrawnFields) {
  CampaignSpec s = test::small_spec(2);
  s.vary.push_back(parse_vary_argument("controller.switching.kind=choice(sign,sat)"));
  s.vary.push_back(parse_vary_argument("controller.failure_compensation=choice(true,false)"));
  const Campaign c(s);
  const std::vector<std::string> header = split_csv_line(results_header(c.columns()));
  const std::vector<ColumnKind> kinds = results_column_kinds(c.column_kinds());
  ASSERT_EQ(kinds.size(), header.size());
  std::vector<std::string> text;
  for (std::size_t k = 0; k < header.size(); ++k)
    if (kinds[k] == ColumnKind::text) text.push_back(header[k]);
  EXPECT_EQ(text, (std::vector<std::string>{"controller.switching.kind", "controller.failure_compensation", "controller",
                                            "status", "message"}));
}

TEST(ResultsTable, ARowHoldsTheDrawnValuesTheStatusAndTheRunsMetrics) {
  const Campaign c(test::small_spec(30));
  const std::vector<std::string> header = split_csv_line(results_header(c.columns()));
  bool saw_invalid = false, saw_finished = false;
  for (std::uint64_t i = 0; i < c.total(); ++i) {
    const SampleResult r = run_sample(c, i, [] { return false; });
    ASSERT_EQ(std::count(r.rows.begin(), r.rows.end(), '\n'), 1) << r.rows;
    const std::vector<std::string> f = split_csv_line(r.rows.substr(0, r.rows.size() - 1));
    ASSERT_EQ(f.size(), header.size());
    EXPECT_EQ(f[0], std::to_string(i));
    const std::vector<json> v = c.draws(i);
    EXPECT_EQ(f[1], format_number(v[0].get<double>()));
    EXPECT_EQ(f[2], std::to_string(v[1].get<int>()));
    EXPECT_EQ(f[4], "adaptive");
    if (v[1].get<int>() == 17) {
      saw_invalid = true;
      EXPECT_EQ(f[5], "invalid");
      EXPECT_EQ(r.failed, 1);
      EXPECT_EQ(f[6], "");  // no metrics
      EXPECT_NE(f.back().find("faults[0].motor: motor 17 out of range 1..16"), std::string::npos) << f.back();
      continue;
    }
    saw_finished = true;
    EXPECT_EQ(f[5], "finished");
    EXPECT_EQ(f.back(), "");
    // The same scenario run directly: the same metrics, to the last digit.
    const Scenario sc = codec::scenario_from_json(c.scenario_json(v));
    const json report = codec::run_report_to_json(sc, runtime::run_headless(sc, [](const Simulation&) {}), 0.0);
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (!report.contains(header[k]) || header[k] == "controller" || header[k] == "status") continue;
      if (header[k] == "refused_commands") continue;
      const double want = report[header[k]].get<double>();  // NaN: a stop figure without a line
      if (std::isnan(want)) EXPECT_TRUE(std::isnan(std::stod(f[k]))) << header[k] << " of sample " << i;
      else EXPECT_EQ(std::stod(f[k]), want) << header[k] << " of sample " << i;
    }
  }
  EXPECT_TRUE(saw_invalid);
  EXPECT_TRUE(saw_finished);
}

TEST(ResultsTable, ADivergedRunIsARowWithItsTimeAndReason) {
  CampaignSpec s = test::small_spec(1);
  s.vary = {parse_vary_argument("limits.max_abs_e=choice(0.3)")};
  const Campaign c(s);
  const SampleResult r = run_sample(c, 0, [] { return false; });
  const std::vector<std::string> f = split_csv_line(r.rows.substr(0, r.rows.size() - 1));
  EXPECT_EQ(f[3], "diverged");
  EXPECT_EQ(r.failed, 1);
  EXPECT_NE(f.back().find("diverged at t = "), std::string::npos) << f.back();
  EXPECT_FALSE(f[f.size() - 3].empty());  // diverged_at
}

TEST(ResultsTable, AnInterruptedSampleThrowsAndKeepsNothing) {
  const Campaign c(test::small_spec(2));
  int polls = 0;
  EXPECT_THROW(run_sample(c, 0, [&] { return ++polls > 5; }), SampleInterrupted);
  EXPECT_EQ(polls, 6);
}

}  // namespace
}  // namespace hstsim::study
