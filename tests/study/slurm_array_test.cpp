// run_campaign_on_slurm's own handling of sbatch and scancel, with stand-in scripts for them
// (the real Slurm runs in tests/cluster): what the child is given (arguments, environment, the
// null device for stdin, its output in files), a failed job's report, and a stop that kills
// sbatch and cancels the job.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "server/study/campaign.hpp"
#include "server/study/slurm_array.hpp"
#include "study_fixture.hpp"

namespace hstsim::study {
namespace {

namespace fs = std::filesystem;
using test::slurp;

class SlurmArrayTest : public test::TempDirTest {
 protected:
  /// An executable shell script at dir(name).
  std::string script(const std::string& name, const std::string& body) const {
    const std::string path = dir(name);
    std::ofstream(path) << "#!/bin/sh\n" << body;
    ::chmod(path.c_str(), 0755);
    return path;
  }
  SlurmArray slurm() const {
    SlurmArray s;
    s.script = dir("task.sbatch");
    s.shards = 2;
    s.sbatch_options = {"--partition=p"};
    s.hstsim = "/opt/hstsim";
    return s;
  }
};

TEST_F(SlurmArrayTest, AFailedJobIsReportedWithWhatSbatchAndItsTasksSaid) {
  SlurmArray s = slurm();
  // Records what it was given, says it queued job 42 whose task 1 wrote a line, and fails.
  s.sbatch = script("sbatch",
                    "echo \"$@\" > \"" + dir("args") + "\"\n"
                    "echo \"$CAMPAIGN|$RESULTS|$HSTSIM|$HOME\" > \"" + dir("env") + "\"\n"
                    "if read -r line; then echo stdin-not-empty >> \"" + dir("env") + "\"; fi\n"
                    "echo 42\n"
                    "echo 'task 1 broke' > \"$RESULTS/hstsim-shard-42_1.out\"\n"
                    "echo 'sbatch: error: Job failed' >&2\n"
                    "exit 3\n");
  const Campaign c(test::small_spec(4));
  const std::string work = dir("eval");
  try {
    run_campaign_on_slurm(s, c, work, nullptr, {});
    FAIL() << "a failed job returned rows";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("Slurm job 42 (2 array tasks of " + s.script + " in " + work + ") failed: sbatch --wait exited 3"),
              std::string::npos) << m;
    EXPECT_NE(m.find("(sbatch: error: Job failed)"), std::string::npos) << m;
    EXPECT_NE(m.find("; task 1: task 1 broke"), std::string::npos) << m;
    EXPECT_EQ(m.find("task 0:"), std::string::npos) << m;  // it wrote nothing
  }
  EXPECT_EQ(slurp(dir("args")), "--parsable --wait --array=0-1 --chdir=" + work + " --export=ALL --partition=p --output=" + work +
                                    "/hstsim-shard-%A_%a.out " + s.script +
                                    "\n");
  EXPECT_EQ(slurp(dir("env")), work + "/campaign.json|" + work + "|/opt/hstsim|" + std::getenv("HOME") + "\n");
  EXPECT_TRUE(fs::exists(work + "/campaign.json"));
}

TEST_F(SlurmArrayTest, AStopKillsSbatchAndCancelsTheJob) {
  SlurmArray s = slurm();
  s.sbatch = script("sbatch", "echo 43\nexec sleep 60\n");
  s.scancel = script("scancel", "echo \"$@\" > \"" + dir("cancelled") + "\"\n");
  const Campaign c(test::small_spec(4));
  std::atomic<bool> stop{false};
  std::thread raise([&] {
    // Once sbatch has said its job id, as a Ctrl-C during the job would.
    while (!fs::exists(dir("eval/sbatch.out")) || slurp(dir("eval/sbatch.out")).empty())
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop = true;
  });
  EXPECT_THROW(run_campaign_on_slurm(s, c, dir("eval"), &stop, {}), SlurmInterrupted);
  raise.join();
  EXPECT_EQ(slurp(dir("cancelled")), "43\n");
}

TEST_F(SlurmArrayTest, AMissingSbatchIsSaid) {
  SlurmArray s = slurm();
  s.sbatch = "hstsim-no-such-sbatch";
  const Campaign c(test::small_spec(4));
  try {
    run_campaign_on_slurm(s, c, dir("eval"), nullptr, {});
    FAIL() << "ran without sbatch";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cannot start hstsim-no-such-sbatch: not found on PATH");
  }
}

}  // namespace
}  // namespace hstsim::study
