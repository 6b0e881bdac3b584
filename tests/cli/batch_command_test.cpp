// `hstsim batch` and `hstsim batch-merge` as a user calls them: refusals before anything runs,
// a real SIGINT in the middle and --resume to the same bytes, shards merged to the same bytes,
// worst/ files that `hstsim run` reproduces, the progress bar on a terminal, memory that does
// not grow with the number of samples.

#include <fcntl.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hstsim_process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using cli_test::slurp;

/// A child hstsim with its stderr in a file.
struct Child {
  pid_t pid = -1;
  fs::path err;
};

Child spawn(const std::vector<std::string>& args, const fs::path& err) {
  Child c;
  c.err = err;
  c.pid = fork();
  if (c.pid == 0) {
    const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    std::vector<char*> argv;
    std::string bin = HSTSIM_BIN;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(HSTSIM_BIN, argv.data());
    _exit(127);
  }
  return c;
}

struct Exit {
  int status = -1;
  long max_rss_kb = 0;
  std::string err;
};

Exit finish(const Child& c) {
  int st = 0;
  rusage ru{};
  wait4(c.pid, &st, 0, &ru);
  Exit e;
  e.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  e.max_rss_kb = ru.ru_maxrss;
  e.err = slurp(c.err);
  return e;
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> w;
  std::istringstream in(s);
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

class BatchCommand : public cli_test::ScratchDirTest<true> {
 protected:
  Exit batch(const std::string& args) { return finish(spawn(words(args), dir_ / "stderr.txt")); }
  std::string out(const std::string& name) const { return (dir_ / name).string(); }

  /// Every file of a finished campaign directory, byte for byte.
  void expect_same_files(const fs::path& a, const fs::path& b) {
    std::size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(a)) {
      if (!e.is_regular_file()) continue;
      const fs::path rel = fs::relative(e.path(), a);
      EXPECT_TRUE(fs::exists(b / rel)) << rel;
      EXPECT_EQ(slurp(e.path()), slurp(b / rel)) << rel << " differs";
      ++n;
    }
    EXPECT_GE(n, 8u);  // campaign.json, results.csv, summary.json, plots, worst files
  }
};

// 200 s of paper-case2 with the fault start, the motor and the stuck force drawn.
const std::string kCampaign =
    "batch --quiet --scenario paper-case2 --duration 200 --seed 5 --worst 4"
    " --vary faults[0].from=uniform(50,190) --vary faults[0].motor,faults[1].motor,faults[2].motor=int(1,16)"
    " --vary faults[0].force[0].const=uniform(0,4e5)";

TEST_F(BatchCommand, BadInputIsRefusedBeforeAnythingRunsEveryMistakeNamed) {
  const Exit e = batch("batch --quiet --scenario paper-case2 --samples 4 --vary faults[4].from=uniform(1,2)"
                       " --vary controller.r2=uniform(3,1) --vary faults[0].motor=normal(3,1) --vary nonsense --out " +
                       out("never"));
  EXPECT_EQ(e.status, 2) << e.err;
  EXPECT_NE(e.err.find("hstsim batch: --vary faults[4].from=uniform(1,2): faults[4].from: faults[4] does not exist"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("--vary nonsense: expected PATH=DIST"), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(out("never")));
  const Exit f = batch("batch --quiet --scenario paper-case2 --samples 4 --vary controller.r2=uniform(3,1)"
                       " --vary faults[0].motor=normal(3,1) --out " + out("never"));
  EXPECT_EQ(f.status, 2);
  EXPECT_EQ(f.err,
            "hstsim batch: --vary controller.r2=uniform(3,1): \"uniform(3,1)\": a must be less than b\n"
            "hstsim batch: --vary faults[0].motor=normal(3,1): faults[0].motor is an integer field: it takes int(a,b), "
            "a choice of integers or a grid of integers (got normal(3,1))\n");
  for (const auto& [args, words] : std::vector<std::pair<std::string, std::string>>{
           {"batch --quiet --scenario paper-case2 --vary faults[0].from=uniform(1,2) --out " + out("never"), "--samples: is required"},
           {"batch --quiet --scenario paper-case2 --samples 2 --vary faults[0].from=uniform(1,2)", "--out: is required"},
           {"batch --quiet --scenario paper-case9 --samples 2 --out " + out("never"), "neither a readable file nor a preset"},
           {"batch --quiet --scenario paper-case2 --samples 2 --dt 0 --out " + out("never"), "--dt: must be > 0"},
           {"batch --quiet --scenario paper-case2 --samples 2 --shard 2/2 --out " + out("never"), "shard 2 of 2 does not exist"},
           {"batch --quiet --resume " + out("never"), "holds no campaign"},
           {"batch --quiet --spec " + out("missing.json") + " --out " + out("never"), "cannot read"},
           {"batch --quiet --scenario paper-case2 --samples 2 --format xlsx --out " + out("never"), "--format"},
           {"batch --quiet --scenario paper-case2 --samples 2 --format mat --mat-version 7 --out " + out("never"), "--mat-version"},
       }) {
    const Exit r = batch(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(out("never")));
}

TEST_F(BatchCommand, SigintStopsCleanlyAndResumeFinishesToTheSameBytes) {
  // results.mat too: written from results.csv at the end, by the resume as by the whole run.
  const std::string campaign = kCampaign + " --samples 120 --jobs 1 --format csv,mat";
  ASSERT_EQ(batch(campaign + " --out " + out("whole")).status, 0);

  // The same campaign, stopped with a real SIGINT once a few rows are on disk.
  const Child c = spawn(words(campaign + " --out " + out("cut")), dir_ / "cut.txt");
  const fs::path table = dir_ / "cut" / "results.csv";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  auto rows = [&] {
    const std::string t = slurp(table);
    return std::count(t.begin(), t.end(), '\n');
  };
  while (rows() < 6 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(c.pid, SIGINT), 0);
  const Exit e = finish(c);
  ASSERT_EQ(e.status, 130) << e.err;
  EXPECT_NE(e.err.find("finish with: hstsim batch --resume " + out("cut")), std::string::npos) << e.err;
  const long kept = rows() - 1;
  EXPECT_GE(kept, 5);
  EXPECT_LT(kept, 120) << "the campaign ended before the signal";
  EXPECT_FALSE(fs::exists(dir_ / "cut" / "summary.json"));
  // What was kept is the uninterrupted run's first rows (one job: no gaps).
  const std::string whole = slurp(dir_ / "whole" / "results.csv");
  const std::string part = slurp(table);
  EXPECT_EQ(whole.substr(0, part.size()), part);

  EXPECT_FALSE(fs::exists(dir_ / "cut" / "results.mat"));
  // The formats are the campaign's (campaign.json): not changed on resuming.
  const Exit refused = batch("batch --quiet --resume " + out("cut") + " --format csv");
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_NE(refused.err.find("only --jobs and --quiet go with it"), std::string::npos) << refused.err;

  const Exit r = batch("batch --quiet --resume " + out("cut"));
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir_ / "whole" / "results.mat"));
  expect_same_files(dir_ / "whole", dir_ / "cut");
}

TEST_F(BatchCommand, ShardsMergedGiveTheUnshardedCampaignByteForByte) {
  const std::string campaign = kCampaign + " --samples 30 --format mat";
  ASSERT_EQ(batch(campaign + " --jobs 2 --out " + out("whole")).status, 0);
  for (int k = 0; k < 3; ++k) {
    const Exit e = batch(campaign + " --jobs 1 --shard " + std::to_string(k) + "/3 --out " + out("shard" + std::to_string(k)));
    ASSERT_EQ(e.status, 0) << e.err;
    EXPECT_NE(e.err.find("shard complete"), std::string::npos) << e.err;
  }
  const Exit m = batch("batch-merge " + out("shard2") + " " + out("shard0") + " " + out("shard1") + " --out " + out("merged"));
  ASSERT_EQ(m.status, 0) << m.err;
  ASSERT_TRUE(fs::exists(dir_ / "merged" / "results.mat"));
  EXPECT_FALSE(fs::exists(dir_ / "shard0" / "results.mat"));  // a shard writes none: the merge does
  expect_same_files(dir_ / "whole", dir_ / "merged");
  const Exit again = batch("batch-merge " + out("shard0") + " " + out("shard1") + " --out " + out("merged2"));
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("shard 2/3 is missing"), std::string::npos) << again.err;
}

TEST_F(BatchCommand, HstsimRunReproducesEveryWorstSample) {
  ASSERT_EQ(batch(kCampaign + " --samples 12 --out " + out("c")).status, 0);
  const json summary = json::parse(slurp(dir_ / "c" / "summary.json"));
  const std::string table = slurp(dir_ / "c" / "results.csv");
  std::vector<std::string> header;
  {
    std::istringstream h(table.substr(0, table.find('\n')));
    for (std::string f; std::getline(h, f, ',');) header.push_back(f);
  }
  const json& worst = summary["controllers"]["adaptive"]["worst"];
  ASSERT_EQ(worst.size(), 4u);
  for (const json& w : worst) {
    const std::string run_dir = out("run" + std::to_string(w["sample"].get<int>()));
    const Exit r = batch("run --quiet --scenario " + (dir_ / "c" / w["file"].get<std::string>()).string() + " --out " + run_dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const json metrics = json::parse(slurp(fs::path(run_dir) / "metrics.json"));
    const std::string key = "\n" + std::to_string(w["sample"].get<int>()) + ",";
    const std::size_t at = table.find(key) + 1;
    std::istringstream row(table.substr(at, table.find('\n', at) - at));
    std::vector<std::string> f;
    for (std::string x; std::getline(row, x, ',');) f.push_back(x);
    int compared = 0;
    for (std::size_t k = 0; k < header.size(); ++k)
      if (metrics.contains(header[k]) && metrics[header[k]].is_number() && header[k] != "wall_s") {
        EXPECT_EQ(std::stod(f[k]), metrics[header[k]].get<double>()) << header[k] << " of sample " << w["sample"];
        ++compared;
      }
    EXPECT_GE(compared, 9);
  }
}

// --compare: one row per controller and sample, in the list's order, the summary per controller;
// with a file's own compare list (controller objects) the same; mistakes named.
TEST_F(BatchCommand, CompareRunsEveryControllerOnEverySample) {
  ASSERT_EQ(batch(kCampaign + " --samples 3 --compare adaptive,fixed_gain,pid --out " + out("c")).status, 0);
  const std::string table = slurp(dir_ / "c" / "results.csv");
  std::vector<std::string> lines;
  {
    std::istringstream in(table);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_EQ(lines.size(), 1u + 3u * 3u) << table;
  const char* order[] = {"adaptive", "fixed_gain", "pid"};
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::istringstream row(lines[i]);
    std::vector<std::string> f;
    for (std::string x; std::getline(row, x, ',');) f.push_back(x);
    ASSERT_GE(f.size(), 5u);
    EXPECT_EQ(f[0], std::to_string((i - 1) / 3)) << lines[i];
    EXPECT_EQ(f[4], order[(i - 1) % 3]) << lines[i];  // sample, three drawn values, controller
  }
  const json summary = json::parse(slurp(dir_ / "c" / "summary.json"));
  for (const char* kind : order) EXPECT_EQ(summary["controllers"][kind]["count"], 3) << kind;
  EXPECT_EQ(json::parse(slurp(dir_ / "c" / "campaign.json"))["compare"], json::array({"adaptive", "fixed_gain", "pid"}));

  // The scenario file's own list, objects with names.
  json sc = json::parse(slurp(fs::path(HSTSIM_SOURCE_DIR) / "assets" / "scenarios" / "paper-case2.json"));
  sc["compare"] = json::array({json{{"name", "sgn"}}, json{{"name", "sat"}, {"switching", {{"kind", "sat"}}}}});
  std::ofstream(dir_ / "cmp.json") << sc.dump();
  ASSERT_EQ(batch("batch --quiet --scenario " + out("cmp.json") + " --duration 60 --samples 2 --vary faults[0].from=uniform(10,50) --out " +
                  out("d"))
                .status,
            0)
      << slurp(dir_ / "stderr.txt");
  const json s2 = json::parse(slurp(dir_ / "d" / "summary.json"));
  EXPECT_EQ(s2["controllers"]["sgn"]["count"], 2);
  EXPECT_EQ(s2["controllers"]["sat"]["count"], 2);

  const Exit both = batch(kCampaign + " --samples 3 --compare adaptive,pid --controller pid --out " + out("e"));
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("--controller"), std::string::npos) << both.err;
  EXPECT_FALSE(fs::exists(dir_ / "e" / "results.csv"));
}

TEST_F(BatchCommand, TheProgressBarShowsDoneFailedRateAndEtaOnATerminalOnly) {
  const cli_test::Screen tty = cli_test::run_on_terminal(words("batch --scenario paper-case2 --duration 100 --samples 40 --jobs 1"
                                                              " --vary faults[0].motor=int(1,17) --out " + out("tty")));
  if (tty.no_terminal) GTEST_SKIP() << tty.why;
  const std::string& screen = tty.text;
  ASSERT_EQ(tty.status, 0) << tty.why << screen;
  EXPECT_NE(screen.find("\r["), std::string::npos) << screen;
  EXPECT_NE(screen.find("40/40 samples"), std::string::npos) << screen;
  EXPECT_NE(screen.find(" failed, "), std::string::npos) << screen;
  EXPECT_NE(screen.find("/s, ETA "), std::string::npos) << screen;
  // Without a terminal: no bar, only the closing line.
  const Exit e = batch("batch --scenario paper-case2 --duration 20 --samples 3 --vary faults[0].motor=int(1,16) --out " + out("pipe"));
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_EQ(e.err.find('\r'), std::string::npos) << e.err;
  EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
}

TEST_F(BatchCommand, MemoryDoesNotGrowWithTheNumberOfSamples) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "under a sanitizer the peak RSS measures its shadow memory and quarantine, not hstsim";
#endif
  // Peak RSS at 1,500 and 15,000 samples of a 0.2 s run. The rows stream to disk and no trace is
  // kept; what does grow is what the summary and the plots read back after the runs: 8 bytes per
  // finished row for each summarised number (4 metrics, the rank, 3 drawn values: 64 bytes), and
  // while the ECDF is drawn its curve (a sorted copy and two points per row: 40 bytes). The
  // budget is 128 bytes per row and 1 MiB of allocator noise: keeping the rows' text (about 250
  // bytes each) or a trace per sample would exceed it.
  const std::string c = "batch --quiet --scenario paper-case2 --duration 0.2 --jobs 2"
                        " --vary faults[0].from=uniform(0,0.1) --vary faults[0].motor,faults[1].motor,faults[2].motor=int(1,16)"
                        " --vary faults[0].force[0].const=uniform(0,4e5) --samples ";
  const Exit small = batch(c + "1500 --out " + out("small"));
  ASSERT_EQ(small.status, 0) << small.err;
  const Exit large = batch(c + "15000 --out " + out("large"));
  ASSERT_EQ(large.status, 0) << large.err;
  const long growth_kb = large.max_rss_kb - small.max_rss_kb;
  RecordProperty("rss_small_kb", static_cast<int>(small.max_rss_kb));
  RecordProperty("rss_large_kb", static_cast<int>(large.max_rss_kb));
  EXPECT_LT(growth_kb * 1024, 13500L * 128 + 1024 * 1024)
      << "peak RSS " << small.max_rss_kb << " kB at 1,500 samples, " << large.max_rss_kb << " kB at 15,000";
}

TEST_F(BatchCommand, TheCommittedCampaignFileRuns) {
  const Exit e = batch("batch --quiet --spec " HSTSIM_SOURCE_DIR "/assets/campaigns/paper-case2-faults.json --samples 3"
                       " --duration 150 --out " + out("spec"));
  ASSERT_EQ(e.status, 0) << e.err;
  const json rec = json::parse(slurp(dir_ / "spec" / "campaign.json"));
  EXPECT_EQ(rec["samples"], 3);
  EXPECT_EQ(rec["seed"], 2018);
  EXPECT_EQ(rec["scenario_source"], "paper-case2");
  const std::string header = slurp(dir_ / "spec" / "results.csv").substr(0, 60);
  EXPECT_EQ(header.rfind("sample,fault_start,motor,stuck_force,controller,status,", 0), 0u) << header;
}

}  // namespace
