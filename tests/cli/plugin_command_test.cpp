// Plugin control laws (engine/plugin/hstsim_controller.h) through the binary, with real shared
// libraries built by this build: the pid example against the built-in pid, bit for bit on every
// preset; a discrete law's calls; a law that returns NaN; and each bad plugin refused with exit
// 2, naming its field, writing nothing.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "hstsim_process.hpp"

namespace {

namespace fs = std::filesystem;

using namespace cli_test;

class PluginCommand : public cli_test::ScratchDirTest<true> {
 protected:
  /// A scenario file in dir_ with this controller object.
  std::string scenario_with(const nlohmann::json& controller, double duration = 2.0) {
    const fs::path file = dir_ / "scenario.json";
    std::ofstream(file) << nlohmann::json{{"duration", duration}, {"controller", controller}}.dump();
    return file.string();
  }
};

// The pid example mirrors the built-in's arithmetic in its order: the same trace, byte for byte.
TEST_F(PluginCommand, PidPluginReproducesTheBuiltinPidOnEveryPreset) {
  for (const char* preset : {"paper-case1", "paper-case2", "paper-case3", "paper-case4", "paper-case5", "paper-case5-scaled"}) {
    const fs::path a = dir_ / (std::string(preset) + "-builtin"), b = dir_ / (std::string(preset) + "-plugin");
    Result r = hstsim(std::string("run --quiet --scenario ") + preset + " --controller pid --out " + a.string());
    ASSERT_EQ(r.status, 0) << r.err;
    r = hstsim(std::string("run --quiet --scenario ") + preset + " --controller plugin:" + PID_PLUGIN + " --out " + b.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string builtin = slurp(a / "trace.csv");
    EXPECT_GT(builtin.size(), 1000u) << preset;
    EXPECT_TRUE(builtin == slurp(b / "trace.csv")) << preset << ": trace.csv differs";
  }
}

TEST_F(PluginCommand, ComparesAPluginWithThePapersLawUnderItsLibraryName) {
  const Result r = hstsim("run --quiet --scenario paper-case2 --duration 50 --compare adaptive,plugin:" +
                          std::string(SLIDING_MODE_PLUGIN) + " --out " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "trace-adaptive.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "trace-sliding_mode.csv"));
  const nlohmann::json m = nlohmann::json::parse(slurp(dir_ / "out" / "metrics.json"));
  EXPECT_EQ(m["sliding_mode"]["status"], "finished") << m.dump();
  // It tracks: the reference is reached within a metre at the end of the first ramp-up.
  EXPECT_LT(m["sliding_mode"]["max_abs_e"].get<double>(), 1.0) << m["sliding_mode"].dump();
}

// Called at t = 0, 0.01, 0.02, ...: the k-th call commands k N per motor, held until the next.
TEST_F(PluginCommand, DiscreteLawIsCalledEveryPeriodAndHeld) {
  const std::string file = scenario_with({{"kind", "plugin"},
                                          {"plugin", {{"library", DISCRETE_COUNTER_PLUGIN}, {"config", {{"scale", 1.0}}}}},
                                          {"period", 0.01}});
  const Result r = hstsim("run --quiet --scenario " + file + " --every-steps 5 --out " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream trace(slurp(dir_ / "out" / "trace.csv"));
  std::string line;
  std::getline(trace, line);
  int rows = 0;
  while (std::getline(trace, line)) {
    std::istringstream cells(line);
    std::string cell;
    double v[9];
    for (double& x : v) {
      std::getline(cells, cell, ',');
      x = std::stod(cell);
    }
    const double t = v[0], nu0 = v[8];
    EXPECT_EQ(nu0, std::floor(t / 0.01 + 1e-9) + 1.0) << "t = " << t;
    ++rows;
  }
  EXPECT_EQ(rows, 401);
}

// A library built against ABI version 1 (its descriptor ends before the diagnostic channels)
// still loads, and runs as the same law built against this header does: the same trace.csv.
TEST_F(PluginCommand, AnABIVersion1LibraryRunsAsBefore) {
  std::string traces[2];
  int k = 0;
  for (const char* library : {DISCRETE_COUNTER_PLUGIN, ABI_V1_COUNTER_PLUGIN}) {
    const fs::path out = dir_ / ("out" + std::to_string(k));
    const std::string file = scenario_with({{"kind", "plugin"}, {"plugin", {{"library", library}}}, {"period", 0.01}});
    const Result r = hstsim("run --quiet --scenario " + file + " --every-steps 5 --out " + out.string());
    ASSERT_EQ(r.status, 0) << library << ": " << r.err;
    traces[k++] = slurp(out / "trace.csv");
  }
  EXPECT_EQ(traces[0].substr(0, traces[0].find('\n')).find("diag_"), std::string::npos) << "no diagnostic columns";
  EXPECT_FALSE(traces[0].empty());
  EXPECT_EQ(traces[0], traces[1]);
}

TEST_F(PluginCommand, PeriodMustBeAWholeMultipleOfDt) {
  const std::string file =
      scenario_with({{"kind", "plugin"}, {"plugin", {{"library", DISCRETE_COUNTER_PLUGIN}}}, {"period", 0.0125}});
  const Result r = hstsim("run --quiet --scenario " + file + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("controller.period"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("whole multiple of dt"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(PluginCommand, NonFiniteCommandStopsTheRunAsDiverged) {
  const Result r = hstsim("run --quiet --scenario " + scenario_with({{"kind", "plugin"}, {"plugin", {{"library", NON_FINITE_PLUGIN}}}}) +
                          " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 1) << r.err;  // a run that diverged
  const nlohmann::json m = nlohmann::json::parse(slurp(dir_ / "out" / "metrics.json"));
  EXPECT_EQ(m["status"], "diverged") << m.dump();
  EXPECT_EQ(m["diverged_at"], 1.0) << m.dump();
  EXPECT_NE(m.dump().find("non_finite"), std::string::npos) << m.dump();
}

struct BadPlugin {
  std::string controller;  // --controller
  std::string field, words;
};

TEST_F(PluginCommand, BadPluginsAreRefusedNamingTheFieldAndWriteNothing) {
  const std::string missing = (dir_ / "libmissing.so").string();
  for (const BadPlugin& b : {BadPlugin{"plugin:" + missing, "controller.plugin.library", "cannot be loaded"},
                             BadPlugin{"plugin:" + std::string(NO_ENTRY_PLUGIN), "controller.plugin.library", "hstsim_controller_v1"},
                             BadPlugin{"plugin:" + std::string(WRONG_ABI_PLUGIN), "controller.plugin.library", "ABI version 42"}}) {
    const Result r = hstsim("run --quiet --scenario paper-case2 --controller " + b.controller + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.status, 2) << b.controller << ": " << r.err;
    EXPECT_NE(r.err.find(b.field), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(b.words), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << b.controller;
  }
  // A config the law refuses, in the law's own words.
  const std::string file =
      scenario_with({{"kind", "plugin"}, {"plugin", {{"library", PID_PLUGIN}, {"config", {{"kq", 1.0}}}}}});
  const Result r = hstsim("run --quiet --scenario " + file + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("controller.plugin.config"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key \"kq\""), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(PluginCommand, BatchRunsAPluginOnEverySample) {
  const Result r = hstsim("batch --quiet --scenario paper-case2 --duration 20 --controller plugin:" + std::string(PID_PLUGIN) +
                          " --vary 'train.mass=uniform(3.8e5,4.2e5)' --samples 3 --jobs 2 --out " + (dir_ / "camp").string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream rows(slurp(dir_ / "camp" / "results.csv"));
  std::string line;
  int n = 0;
  while (std::getline(rows, line)) n += line.find("finished") != std::string::npos;
  EXPECT_EQ(n, 3) << slurp(dir_ / "camp" / "results.csv");
}

}  // namespace
