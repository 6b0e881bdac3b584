// A campaign directory over its life: the same files whatever the jobs, the shards and their
// merge order; a table cut short by a killed process resumed without redoing or losing a sample;
// refusals that leave nothing behind.

#include <gtest/gtest.h>

#include <filesystem>

#include "server/codec/json_reader.hpp"
#include "server/study/campaign_directory.hpp"
#include "server/study/results_table.hpp"
#include "study_fixture.hpp"

namespace hstsim::study {
namespace {

namespace fs = std::filesystem;
using test::slurp;
using test::small_spec;

class CampaignDirectory : public test::TempDirTest {
 protected:
  BatchOptions options(int jobs) const {
    BatchOptions o;
    o.jobs = jobs;
    return o;  // no renderer: the plots have their own test
  }
  /// The files a finished campaign is judged by.
  void expect_same(const std::string& a, const std::string& b) {
    for (const char* f : {"results.csv", "summary.json", "campaign.json"})
      EXPECT_EQ(slurp(fs::path(a) / f), slurp(fs::path(b) / f)) << f << " of " << a << " and " << b;
    for (const auto& e : fs::recursive_directory_iterator(fs::path(a) / "worst")) {
      if (!e.is_regular_file()) continue;
      const fs::path rel = fs::relative(e.path(), a);
      EXPECT_EQ(slurp(e.path()), slurp(fs::path(b) / rel)) << rel;
    }
  }
};

TEST_F(CampaignDirectory, TheJobsChangeNothing) {
  const BatchResult one = start_campaign(small_spec(), {}, dir("j1"), options(1));
  ASSERT_TRUE(one.complete && one.finished) << one.error;
  const BatchResult three = start_campaign(small_spec(), {}, dir("j3"), options(3));
  ASSERT_TRUE(three.finished) << three.error;
  expect_same(dir("j1"), dir("j3"));
  int worst = 0;
  for (const auto& e : fs::directory_iterator(fs::path(dir("j1")) / "worst/adaptive")) worst += e.is_regular_file();
  EXPECT_EQ(worst, 3);
  EXPECT_FALSE(fs::exists(fs::path(dir("j1")) / "results.resume.csv"));
}

TEST_F(CampaignDirectory, ShardsMergedInAnyOrderGiveTheUnshardedFiles) {
  ASSERT_TRUE(start_campaign(small_spec(), {}, dir("whole"), options(2)).finished);
  for (std::uint64_t k = 0; k < 4; ++k) {
    const BatchResult r = start_campaign(small_spec(), {k, 4}, dir("shard" + std::to_string(k)), options(1));
    ASSERT_TRUE(r.complete) << r.error;
    EXPECT_FALSE(r.finished);  // a shard writes no summary: the merge does
    EXPECT_FALSE(fs::exists(fs::path(dir("shard" + std::to_string(k))) / "summary.json"));
  }
  const BatchResult m = merge_campaigns({dir("shard3"), dir("shard1"), dir("shard0"), dir("shard2")}, dir("merged"), {});
  ASSERT_TRUE(m.finished) << m.error;
  expect_same(dir("whole"), dir("merged"));
}

TEST_F(CampaignDirectory, MergeRefusesMissingRepeatedForeignAndUnfinishedShards) {
  for (std::uint64_t k = 0; k < 3; ++k) ASSERT_TRUE(start_campaign(small_spec(), {k, 3}, dir("s" + std::to_string(k)), options(1)).complete);
  CampaignSpec other = small_spec();
  other.seed = 99;
  ASSERT_TRUE(start_campaign(other, {1, 3}, dir("foreign"), options(1)).complete);
  auto refusal = [&](const std::vector<std::string>& dirs) -> std::string {
    try {
      merge_campaigns(dirs, dir("out"), {});
    } catch (const Refusal& e) {
      EXPECT_FALSE(fs::exists(fs::path(dir("out")) / "results.csv"));
      return to_string(e.error());
    }
    return "merged";
  };
  EXPECT_NE(refusal({dir("s0"), dir("s1")}).find("shard 2/3 is missing"), std::string::npos);
  EXPECT_NE(refusal({dir("s0"), dir("s1"), dir("s1")}).find("is shard 1 again"), std::string::npos);
  EXPECT_NE(refusal({dir("s0"), dir("foreign"), dir("s2")}).find("is a shard of another campaign"), std::string::npos);
  // A shard cut short: the merge names the missing sample and how to finish it.
  const fs::path t = fs::path(dir("s1")) / "results.csv";
  std::string text = slurp(t);
  text.erase(text.rfind('\n', text.size() - 2) + 1);
  std::ofstream(t, std::ios::binary) << text;
  const std::string cut = refusal({dir("s0"), dir("s1"), dir("s2")});
  EXPECT_NE(cut.find("is not in its results.csv: finish the shard with hstsim batch --resume"), std::string::npos) << cut;
}

TEST_F(CampaignDirectory, AKilledRunIsResumedWithoutRedoingOrLosingASample) {
  ASSERT_TRUE(start_campaign(small_spec(), {}, dir("whole"), options(2)).finished);
  // A run killed with SIGKILL in mid-write: the first rows, the next one cut in the middle, no summary.
  ASSERT_TRUE(start_campaign(small_spec(), {}, dir("killed"), options(2)).finished);
  const std::string table = slurp(fs::path(dir("whole")) / "results.csv");
  std::size_t cut = 0;
  for (int line = 0; line < 10; ++line) cut = table.find('\n', cut) + 1;
  std::ofstream(fs::path(dir("killed")) / "results.csv", std::ios::binary) << table.substr(0, cut + 17);
  for (const char* f : {"summary.json"}) fs::remove(fs::path(dir("killed")) / f);
  fs::remove_all(fs::path(dir("killed")) / "worst");
  const BatchResult r = resume_campaign(dir("killed"), options(2));
  ASSERT_TRUE(r.finished) << r.error;
  EXPECT_EQ(r.progress.ran, 24u - 9u);  // header + 9 complete rows were kept
  expect_same(dir("whole"), dir("killed"));
}

TEST_F(CampaignDirectory, AResumeThatWasItselfKilledKeepsItsRowsToo) {
  ASSERT_TRUE(start_campaign(small_spec(), {}, dir("whole"), options(2)).finished);
  const std::string table = slurp(fs::path(dir("whole")) / "results.csv");
  std::vector<std::string> lines;
  for (std::size_t p = 0; p < table.size();) {
    const std::size_t e = table.find('\n', p);
    lines.push_back(table.substr(p, e - p + 1));
    p = e + 1;
  }
  // results.csv holds samples 0-4, results.resume.csv 5-9 and half of 10, as a killed resume leaves them.
  ASSERT_TRUE(start_campaign(small_spec(), {}, dir("twice"), options(1)).finished);
  std::string first = lines[0], staged = lines[0];
  for (int i = 1; i <= 5; ++i) first += lines[i];
  for (int i = 6; i <= 10; ++i) staged += lines[i];
  staged += lines[11].substr(0, 20);
  std::ofstream(fs::path(dir("twice")) / "results.csv", std::ios::binary) << first;
  std::ofstream(fs::path(dir("twice")) / "results.resume.csv", std::ios::binary) << staged;
  const BatchResult r = resume_campaign(dir("twice"), options(2));
  ASSERT_TRUE(r.finished) << r.error;
  EXPECT_EQ(r.progress.ran, 24u - 10u);
  expect_same(dir("whole"), dir("twice"));
}

TEST_F(CampaignDirectory, AFinishedCampaignResumedIsOnlyFinishedAgain) {
  ASSERT_TRUE(start_campaign(small_spec(), {}, dir("c"), options(2)).finished);
  const std::string before = slurp(fs::path(dir("c")) / "results.csv");
  const BatchResult r = resume_campaign(dir("c"), options(2));
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.progress.ran, 0u);
  EXPECT_EQ(slurp(fs::path(dir("c")) / "results.csv"), before);
}

TEST_F(CampaignDirectory, ADirectoryWithACampaignIsNotOverwritten) {
  ASSERT_TRUE(start_campaign(small_spec(3), {}, dir("c"), options(1)).finished);
  const std::string before = slurp(fs::path(dir("c")) / "results.csv");
  try {
    start_campaign(small_spec(5), {}, dir("c"), options(1));
    FAIL() << "overwrote a campaign";
  } catch (const Refusal& e) {
    EXPECT_EQ(e.path(), "--out");
    EXPECT_NE(std::string(e.what()).find("holds a campaign already"), std::string::npos);
  }
  EXPECT_EQ(slurp(fs::path(dir("c")) / "results.csv"), before);
}

TEST_F(CampaignDirectory, ABadSpecLeavesNoDirectory) {
  CampaignSpec s = small_spec();
  s.vary.push_back(parse_vary_argument("faults[9].from=uniform(1,2)"));
  EXPECT_THROW(start_campaign(s, {}, dir("never"), options(1)), Refusal);
  EXPECT_FALSE(fs::exists(dir("never")));
}

TEST_F(CampaignDirectory, CampaignJsonIsTheSpecAndRunsAgainAsOne) {
  ASSERT_TRUE(start_campaign(small_spec(), {}, dir("a"), options(2)).finished);
  const CampaignRecord rec = read_campaign_record(dir("a"));
  CampaignSpec expect = small_spec();
  expect.hstsim_version = rec.spec.hstsim_version;
  EXPECT_EQ(rec.spec, expect);
  EXPECT_FALSE(rec.spec.hstsim_version.empty());
  const nlohmann::json j = nlohmann::json::parse(slurp(fs::path(dir("a")) / "campaign.json"));
  EXPECT_EQ(j["seed"], 11);
  EXPECT_EQ(j["total_samples"], 24);
  EXPECT_EQ(j["scenario"]["name"], "paper-case2");
  // --spec DIR/campaign.json: the same campaign again.
  ASSERT_TRUE(start_campaign(load_campaign_spec((fs::path(dir("a")) / "campaign.json").string()), {}, dir("b"), options(1)).finished);
  expect_same(dir("a"), dir("b"));
}

}  // namespace
}  // namespace hstsim::study
