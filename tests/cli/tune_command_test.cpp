// `hstsim tune` as a user calls it: refusals before anything runs (exit 2, every mistake, no
// directory), the tune file and the flags giving the same tune.csv, --resume refusing other
// options, and tuned.scenario.json reproducing the reported nominal metrics under `hstsim run`.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "hstsim_process.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::hstsim;
using cli_test::slurp;
using nlohmann::json;

const std::string kCampaign = std::string(HSTSIM_SOURCE_DIR) + "/assets/campaigns/paper-case2-faults.json";
// 3 samples of 120 s, 6 evaluations: a few seconds.
const std::string kSmall = " --samples 3 --duration 120 --budget 6 --validate-samples 2 --quiet";

class TuneCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("hstsim_tune_cli_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string dir(const std::string& name) const { return (root_ / name).string(); }
  fs::path root_;
};

TEST_F(TuneCommand, BadInputIsRefusedBeforeAnythingRunsEveryMistakeNamed) {
  const auto r = hstsim("tune --campaign " + kCampaign +
                        " --param 'controller.r7=log(0.1,10)' --param 'controller.r2=log(-1,10)' --objective max_e"
                        " --optimizer newton --budget 1 --out " + dir("x"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("hstsim tune: --param controller.r7=log(0.1,10): controller.r7: no such field"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hstsim tune: --param controller.r2=log(-1,10): log(lo,hi) needs 0 < lo"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hstsim tune: --objective: \"max_e\" is not a metric"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hstsim tune: --optimizer: \"newton\" is not an optimizer"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir("x")));
  const auto resume = hstsim("tune --resume " + dir("x") + " --budget 3");
  EXPECT_EQ(resume.status, 2);
  EXPECT_NE(resume.err.find("--resume: takes the tune from"), std::string::npos) << resume.err;
}

TEST_F(TuneCommand, ATuneFileGivesTheFlagsTuneAndTheTunedScenarioReproducesTheNominalMetrics) {
  const std::string params = " --param 'controller.r1=log(0.2,5)' --param 'controller.r2=log(0.4,10)'";
  const auto flags = hstsim("tune --campaign " + kCampaign + params + kSmall + " --jobs 2 --out " + dir("flags"));
  ASSERT_EQ(flags.status, 0) << flags.err;
  {
    std::ofstream f(dir("tune.json"));
    f << json{{"campaign", kCampaign}, {"params", {"controller.r1=log(0.2,5)", "controller.r2=log(0.4,10)"}}, {"budget", 6},
              {"validate_samples", 2}}
             .dump();
  }
  const auto file = hstsim("tune --spec " + dir("tune.json") + " --samples 3 --duration 120 --quiet --jobs 1 --out " + dir("file"));
  ASSERT_EQ(file.status, 0) << file.err;
  EXPECT_EQ(slurp(dir("flags") + "/tune.csv"), slurp(dir("file") + "/tune.csv"));
  const json report = json::parse(slurp(dir("file") + "/tune.json"));
  const auto run = hstsim("run --scenario " + dir("file") + "/tuned.scenario.json --quiet --out " + dir("run"));
  ASSERT_EQ(run.status, 0) << run.err;
  json metrics = json::parse(slurp(dir("run") + "/metrics.json"));
  metrics.erase("wall_s");
  metrics.erase("steps_per_second");
  EXPECT_EQ(metrics.dump(), report["report"]["best"]["nominal"].dump());
}

}  // namespace
