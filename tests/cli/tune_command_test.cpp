// `hstsim tune` as a user calls it: refusals before anything runs (exit 2, every mistake, no
// directory), the tune file and the flags giving the same tune.csv, --resume refusing other
// options, a real SIGINT and --resume to the same bytes, and tuned.scenario.json reproducing the
// reported nominal metrics under `hstsim run`.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>
#include <vector>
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

class TuneCommand : public cli_test::ScratchDirTest<true> {
 protected:
  std::string dir(const std::string& name) const { return (dir_ / name).string(); }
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

// --slurm's own mistakes, before anything is submitted (tests/cluster/slurm_tune_test.sh runs it).
TEST_F(TuneCommand, SlurmOptionsWithoutAScriptOrWithAMissingOneAreRefused) {
  const std::string base = "tune --campaign " + kCampaign + " --param 'controller.r1=log(0.1,10)' --param 'controller.r2=log(0.1,20)'" + kSmall;
  const auto alone = hstsim(base + " --slurm-shards 4 --out " + dir("a"));
  EXPECT_EQ(alone.status, 2);
  EXPECT_NE(alone.err.find("hstsim tune: --slurm-shards: goes with --slurm SCRIPT"), std::string::npos) << alone.err;
  const auto opt = hstsim(base + " --slurm-opt=--partition=x --out " + dir("b"));
  EXPECT_EQ(opt.status, 2);
  EXPECT_NE(opt.err.find("hstsim tune: --slurm-opt: goes with --slurm SCRIPT"), std::string::npos) << opt.err;
  const auto missing = hstsim(base + " --slurm " + dir("no.sbatch") + " --out " + dir("c"));
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("hstsim tune: --slurm: no file " + dir("no.sbatch")), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir("a")) || fs::exists(dir("b")) || fs::exists(dir("c")));
}

// On a terminal the bar says that the evaluation runs on Slurm, where no samples are counted
// (it showed "sample 0/0"). A stand-in sbatch on PATH queues job 7 and fails at once.
TEST_F(TuneCommand, TheProgressOfATuneOnSlurmSaysSoInsteadOfCountingNoSamples) {
  fs::create_directories(dir("bin"));
  std::ofstream(dir("bin/sbatch")) << "#!/bin/sh\necho 7\nexit 3\n";
  fs::permissions(dir("bin/sbatch"), fs::perms::owner_all);
  std::ofstream(dir("task.sbatch")) << "#!/bin/sh\n";
  const cli_test::Screen tty = cli_test::run_on_terminal(
      {"tune", "--campaign", kCampaign, "--param", "controller.r1=log(0.1,10)", "--optimizer", "cobyla", "--samples", "3",
       "--duration", "120", "--budget", "6", "--validate-samples", "2", "--slurm", dir("task.sbatch"), "--slurm-shards", "2",
       "--out", dir("t")},
      dir("bin"));
  // As the batch command's bar test: a machine without pseudo-terminals cannot show one.
  if (tty.no_terminal) GTEST_SKIP() << tty.why;
  const std::string& screen = tty.text;
  ASSERT_EQ(tty.status, 1) << tty.why << screen;
  EXPECT_NE(screen.find("evaluation 1/6 on Slurm, best none feasible"), std::string::npos) << screen;
  EXPECT_EQ(screen.find("sample "), std::string::npos) << screen;
  EXPECT_NE(screen.find("Slurm job 7 (2 array tasks of " + dir("task.sbatch")), std::string::npos) << screen;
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

TEST_F(TuneCommand, SigintKeepsTheEvaluationsAndResumeFinishesToTheSameBytes) {
  const std::string args = "tune --campaign " + kCampaign +
                           " --param 'controller.r1=log(0.2,5)' --param 'controller.r2=log(0.4,10)' --samples 3 --duration 120"
                           " --budget 14 --validate-samples 2 --quiet --jobs 1";
  ASSERT_EQ(hstsim(args + " --out " + dir("whole")).status, 0);
  // The same tune, a real SIGINT once two evaluations are on disk.
  const std::string err = dir("cut.txt");
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDERR_FILENO);
    execl("/bin/sh", "sh", "-c", ("exec " + std::string(HSTSIM_BIN) + " " + args + " --out " + dir("cut")).c_str(), nullptr);
    _exit(127);
  }
  const fs::path table = dir("cut") + "/tune.csv";
  auto rows = [&] {
    const std::string t = slurp(table);
    return std::count(t.begin(), t.end(), '\n');
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (rows() < 3 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int st = 0;
  waitpid(pid, &st, 0);
  const std::string said = slurp(err);
  ASSERT_TRUE(WIFEXITED(st)) << said;
  ASSERT_EQ(WEXITSTATUS(st), 130) << said;
  EXPECT_NE(said.find("go on with: hstsim tune --resume " + dir("cut")), std::string::npos) << said;
  const long kept = rows() - 1;
  EXPECT_GE(kept, 2);
  EXPECT_LT(kept, 14) << "the tune ended before the signal";
  EXPECT_FALSE(fs::exists(dir("cut") + "/tuned.scenario.json"));
  const std::string whole = slurp(dir("whole") + "/tune.csv");
  EXPECT_EQ(whole.substr(0, slurp(table).size()), slurp(table));
  const auto resumed = hstsim("tune --resume " + dir("cut") + " --quiet --jobs 2");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(slurp(table), whole);
  EXPECT_EQ(slurp(dir("cut") + "/tuned.scenario.json"), slurp(dir("whole") + "/tuned.scenario.json"));
}

}  // namespace
