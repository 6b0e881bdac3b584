#pragma once
// Test support for the campaign tests: a small campaign on paper-case2 (120 s per sample, so a
// few milliseconds each) that varies the fault time, the failed motor (17 of 16 makes invalid
// samples) and the stuck force, and a temporary directory per test.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "server/study/campaign_spec.hpp"

namespace hstsim::study::test {

inline CampaignSpec small_spec(std::uint64_t samples = 24) {
  CampaignSpec s;
  s.scenario = base_scenario_json("paper-case2");
  s.scenario_source = "paper-case2";
  s.duration = 120.0;
  s.samples = samples;
  s.seed = 11;
  s.worst = 3;
  for (const char* v : {"faults[0].from=uniform(20,110)", "faults[0].motor,faults[1].motor,faults[2].motor=int(1,17)",
                        "faults[0].force[0].const=uniform(0,4e5)"})
    s.vary.push_back(parse_vary_argument(v));
  return s;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh directory under the system's temp dir, removed after the test.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("hstsim_study_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  std::string dir(const std::string& name) const { return (root_ / name).string(); }
  std::filesystem::path root_;
};

}  // namespace hstsim::study::test
