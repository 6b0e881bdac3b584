// summary.json's numbers: the percentile definition, the counts, the ranking of the worst
// samples, and worst/ files that reproduce their rows.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/runtime/headless_run.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/study/campaign_directory.hpp"
#include "server/study/campaign_summary.hpp"
#include "server/study/campaign_table.hpp"
#include "server/study/results_table.hpp"
#include "study_fixture.hpp"

namespace hstsim::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(Percentile, LinearBetweenOrderStatisticsAsNumpysDefault) {
  // numpy.percentile([1, 2, 3, 4], [5, 50, 95]) = 1.15, 2.5, 3.85.
  const std::vector<double> v = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(percentile_of_sorted(v, 0.05), 1.15);
  EXPECT_DOUBLE_EQ(percentile_of_sorted(v, 0.50), 2.5);
  EXPECT_DOUBLE_EQ(percentile_of_sorted(v, 0.95), 3.85);
  EXPECT_EQ(percentile_of_sorted(v, 1.0), 4.0);
  EXPECT_EQ(percentile_of_sorted(v, 0.0), 1.0);
  EXPECT_EQ(percentile_of_sorted({7.0}, 0.95), 7.0);
  // 21 values 0..20: p5 is exactly the second.
  std::vector<double> w(21);
  for (int i = 0; i <= 20; ++i) w[static_cast<std::size_t>(i)] = i;
  EXPECT_DOUBLE_EQ(percentile_of_sorted(w, 0.05), 1.0);
  EXPECT_DOUBLE_EQ(percentile_of_sorted(w, 0.95), 19.0);
}

class CampaignSummary : public test::TempDirTest {};

TEST_F(CampaignSummary, CountsPercentilesAndTheWorstAreThoseOfTheTable) {
  CampaignSpec s = test::small_spec(40);
  s.vary.push_back(parse_vary_argument("limits.max_abs_e=choice(10000, 10000, 10000, 0.3)"));  // about 1 in 4 diverges at once
  s.worst = 20;
  const Campaign c(s);
  BatchOptions o;
  o.jobs = 2;
  ASSERT_TRUE(start_campaign(s, {}, dir("c"), o).finished);
  const std::vector<ControllerRows> table = read_campaign_table(c, dir("c") + "/results.csv");
  ASSERT_EQ(table.size(), 1u);
  const ControllerRows& a = table[0];
  EXPECT_EQ(a.name, "adaptive");
  EXPECT_EQ(a.count, 40u);
  EXPECT_GT(a.diverged, 0u);
  EXPECT_GT(a.invalid, 0u);
  EXPECT_EQ(a.finished + a.diverged + a.invalid + a.error, 40u);

  const json summary = json::parse(test::slurp(fs::path(dir("c")) / "summary.json"));
  const json& js = summary["controllers"]["adaptive"];
  EXPECT_EQ(js["count"], 40);
  EXPECT_EQ(js["diverged"], a.diverged);
  EXPECT_EQ(js["invalid"], a.invalid);
  for (std::size_t m = 0; m < summary_metrics().size(); ++m) {
    ASSERT_EQ(a.metric[m].size(), a.finished);
    // A figure a run does not have (the worst delay: this campaign has no line) is left out.
    std::vector<double> v;
    for (double x : a.metric[m])
      if (!std::isnan(x)) v.push_back(x);
    std::sort(v.begin(), v.end());
    const json& p = js[summary_metrics()[m]];
    if (v.empty()) {
      EXPECT_TRUE(p["p50"].is_null() && p["max"].is_null()) << summary_metrics()[m];
      continue;
    }
    EXPECT_EQ(p["p50"].get<double>(), percentile_of_sorted(v, 0.5)) << summary_metrics()[m];
    EXPECT_EQ(p["max"].get<double>(), v.back());
    EXPECT_LE(p["p5"].get<double>(), p["p50"].get<double>());
    EXPECT_LE(p["p50"].get<double>(), p["p95"].get<double>());
  }

  // The worst: the diverged ones first (earliest first), then the largest max |e| after 100 s.
  const json& worst = js["worst"];
  ASSERT_EQ(worst.size(), 20u);
  ASSERT_LT(a.diverged, 20u);  // so that finished samples are ranked too
  bool in_finished = false;
  double previous = 1e300;
  for (const json& w : worst) {
    if (w["status"] == "finished") {
      in_finished = true;
      EXPECT_LE(w["max_abs_e_after_100s"].get<double>(), previous);
      previous = w["max_abs_e_after_100s"].get<double>();
    } else {
      EXPECT_FALSE(in_finished) << "a diverged sample ranked after a finished one";
    }
    EXPECT_TRUE(fs::exists(fs::path(dir("c")) / w["file"].get<std::string>())) << w.dump();
  }
  // No finished sample outside the list is worse than the best one in it.
  for (std::size_t i = 0; i < a.rank.size(); ++i) {
    const bool listed = std::any_of(worst.begin(), worst.end(), [&](const json& w) {
      return w["status"] == "finished" && w["max_abs_e_after_100s"] == a.rank[i];
    });
    if (!listed) {
      EXPECT_LE(a.rank[i], previous);
    }
  }
}

/// Runs the campaign of `s` and checks every worst file of every controller: it lies under
/// worst/<controller>/, names its sample, and `hstsim run` on it gives that row's metrics.
/// Returns the summary.
json expect_worst_files_reproduce_their_rows(const CampaignSpec& s, const std::string& dir) {
  const Campaign c(s);
  const std::size_t controller = 1 + c.columns().size();  // after the sample and the drawn values
  BatchOptions o;
  o.jobs = 2;
  EXPECT_TRUE(start_campaign(s, {}, dir, o).finished);
  const json summary = json::parse(test::slurp(fs::path(dir) / "summary.json"));
  const std::string rows = test::slurp(fs::path(dir) / "results.csv");
  const std::vector<std::string> header = split_csv_line(rows.substr(0, rows.find('\n')));
  for (const auto& [name, per] : summary["controllers"].items()) {
    EXPECT_FALSE(per["worst"].empty()) << name;
    for (const json& w : per["worst"]) {
      const std::string file = w["file"].get<std::string>();
      EXPECT_EQ(file.rfind("worst/" + name + "/", 0), 0u) << file;
      const Scenario sc = codec::scenario_from_text(test::slurp(fs::path(dir) / file));
      EXPECT_NE(sc.name.find("sample " + std::to_string(w["sample"].get<int>())), std::string::npos);
      const json report = codec::run_report_to_json(sc, runtime::run_headless(sc, [](const Simulation&) {}), 0.0);
      std::vector<std::string> f;  // the row of this sample and controller
      for (std::size_t at = rows.find('\n') + 1; at < rows.size(); at = rows.find('\n', at) + 1) {
        std::vector<std::string> line = split_csv_line(rows.substr(at, rows.find('\n', at) - at));
        if (line.at(0) == std::to_string(w["sample"].get<int>()) && line.at(controller) == name) f = line;
      }
      EXPECT_EQ(f.size(), header.size()) << "no row for sample " << w["sample"] << " and " << name;
      if (f.size() != header.size()) continue;
      for (std::size_t k = 0; k < header.size(); ++k)
        if (report.contains(header[k]) && report[header[k]].is_number()) {
          const double want = report[header[k]].get<double>();  // NaN: a stop figure without a line
          if (std::isnan(want)) EXPECT_TRUE(std::isnan(std::stod(f[k]))) << file << " " << header[k];
          else EXPECT_EQ(std::stod(f[k]), want) << file << " " << header[k];
        }
    }
  }
  return summary;
}

TEST_F(CampaignSummary, AWorstFileRunsToItsRowsMetrics) {
  const json summary = expect_worst_files_reproduce_their_rows(test::small_spec(12), dir("c"));
  EXPECT_EQ(summary["controllers"].size(), 1u);
  EXPECT_EQ(summary["controllers"]["adaptive"]["count"], 12);
}

// In a comparison each controller has its own worst samples, each file the drawn scenario with
// that row's controller.
TEST_F(CampaignSummary, AComparisonsWorstFilesRunToTheirControllersRows) {
  CampaignSpec s = test::small_spec(8);
  s.compare = json::array({"adaptive", "fixed_gain", "pid"});
  const json summary = expect_worst_files_reproduce_their_rows(s, dir("c"));
  for (const char* kind : {"adaptive", "fixed_gain", "pid"}) {
    EXPECT_EQ(summary["controllers"][kind]["count"], 8) << kind;
    for (const json& w : summary["controllers"][kind]["worst"])
      EXPECT_EQ(json::parse(test::slurp(fs::path(dir("c")) / w["file"].get<std::string>()))["controller"]["kind"], kind);
  }
}

}  // namespace
}  // namespace hstsim::study
