#include "server/study/slurm_array.hpp"

#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <utility>

// Boost.Process on std::filesystem (Boost.Filesystem is not linked); its headers only here,
// they are heavy to compile.
#define BOOST_PROCESS_USE_STD_FS
#include <boost/process/args.hpp>
#include <boost/process/child.hpp>
#include <boost/process/env.hpp>
#include <boost/process/environment.hpp>
#include <boost/process/io.hpp>
#include <boost/process/search_path.hpp>

#include "server/codec/text_file.hpp"
#include "server/study/campaign_directory.hpp"

namespace hstsim::study {

namespace fs = std::filesystem;

namespace {

/// Array task `task`'s log in job `job`: the name given to sbatch --output (with its patterns
/// %A and %a) and read back when a task failed.
std::string task_log(const std::string& job, const std::string& task) { return "hstsim-shard-" + job + "_" + task + ".out"; }

/// What a child wrote into `path`; nothing when it wrote no such file (a task that never ran).
std::string output_of(const fs::path& path) { return fs::exists(path) ? codec::read_text_file(path) : std::string(); }

std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of("\r\n \t");
  if (end == std::string::npos) return "";
  const std::size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

namespace bp = boost::process;

/// A child process with stdin from /dev/null and stdout, stderr into files; `env` set in a
/// copy of ours. A program without a slash is looked up on PATH.
bp::child spawn(const std::vector<std::string>& argv, const std::vector<std::pair<std::string, std::string>>& env,
                const fs::path& out, const fs::path& err) {
  bp::environment e = boost::this_process::environment();
  for (const auto& [name, value] : env) e[name] = value;
  const fs::path program = argv[0].find('/') == std::string::npos ? bp::search_path(argv[0]) : fs::path(argv[0]);
  if (program.empty()) throw std::runtime_error("cannot start " + argv[0] + ": not found on PATH");
  std::error_code ec;
  bp::child c(program, bp::args(std::vector<std::string>(argv.begin() + 1, argv.end())), bp::std_in < bp::null,
              bp::std_out > out, bp::std_err > err, e, ec);
  if (ec) throw std::runtime_error("cannot start " + argv[0] + ": " + ec.message());
  return c;
}

/// The exit status of `c` (128 + the signal that ended it, as a shell says), polled so that a
/// raised `stop` is seen within 0.1 s: then the child is killed and reaped, and the result is
/// empty.
std::optional<int> wait_for(bp::child& c, const std::atomic<bool>* stop) {
  while (c.running()) {
    if (stop && stop->load()) {
      c.terminate();
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const int status = c.native_exit_code();
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

std::string run_campaign_on_slurm(const SlurmArray& slurm, const Campaign& campaign, const std::string& dir_name,
                                  const std::atomic<bool>* stop, const codec::PluginLoader& plugins) {
  const fs::path dir = fs::absolute(dir_name);
  // A directory left by an earlier, unfinished attempt (a failed task, a stop) is started over:
  // its shards may be of another shard count or candidate.
  fs::remove_all(dir);
  fs::create_directories(dir);
  codec::write_text_file((dir / "campaign.json").string(), campaign_spec_to_json(campaign.spec(), campaign.total()).dump(2) + "\n");
  const std::uint64_t shards = std::max<std::uint64_t>(1, std::min(slurm.shards, campaign.total()));

  std::vector<std::string> argv = {slurm.sbatch, "--parsable", "--wait", "--array=0-" + std::to_string(shards - 1),
                                   "--chdir=" + dir.string(), "--export=ALL"};
  argv.insert(argv.end(), slurm.sbatch_options.begin(), slurm.sbatch_options.end());
  // After the site's options: the failure report reads the tasks' logs by this name.
  argv.push_back("--output=" + (dir / task_log("%A", "%a")).string());
  argv.push_back(slurm.script);
  bp::child sbatch = spawn(
      argv, {{"CAMPAIGN", (dir / "campaign.json").string()}, {"RESULTS", dir.string()}, {"HSTSIM", slurm.hstsim}},
      dir / "sbatch.out", dir / "sbatch.err");
  const std::optional<int> rc = wait_for(sbatch, stop);
  // --parsable prints "id" or "id;cluster" as soon as the job is queued.
  std::string job = last_line(output_of(dir / "sbatch.out"));
  job = job.substr(0, job.find(';'));
  // Ctrl-C reaches sbatch too (one process group), which then ends on its own: stopped either way.
  if (!rc || (stop && stop->load())) {
    if (!job.empty()) {
      bp::child scancel = spawn({slurm.scancel, job}, {}, dir / "scancel.out", dir / "scancel.err");
      wait_for(scancel, nullptr);
    }
    throw SlurmInterrupted{};
  }
  const std::string what = job.empty() ? "sbatch of " + slurm.script + " in " + dir.string()
                                       : "Slurm job " + job + " (" + std::to_string(shards) + " array tasks of " + slurm.script +
                                             " in " + dir.string() + ")";
  if (*rc != 0) {
    std::string m = what + " failed: sbatch --wait exited " + std::to_string(*rc);
    const std::string said = last_line(output_of(dir / "sbatch.err"));
    if (!said.empty()) m += " (" + said + ")";
    for (std::uint64_t k = 0; k < shards && !job.empty(); ++k) {
      const fs::path out = dir / task_log(job, std::to_string(k));
      const std::string tail = last_line(output_of(out));
      if (!tail.empty()) m += "; task " + std::to_string(k) + ": " + tail;
    }
    throw std::runtime_error(m);
  }
  std::vector<std::string> shard_dirs;
  for (std::uint64_t k = 0; k < shards; ++k) shard_dirs.push_back((dir / ("shard-" + std::to_string(k))).string());
  const std::string merged = (dir / "merged").string();
  BatchResult r;
  try {
    r = merge_campaigns(shard_dirs, merged, {}, plugins);
  } catch (const Refusal& e) {
    throw std::runtime_error(what + " ended, but its shards do not merge: " + to_string(e.error()));
  }
  if (!r.error.empty()) throw std::runtime_error(what + ": merging its shards: " + r.error);
  const std::string table = codec::read_text_file((fs::path(merged) / "results.csv").string());
  const std::size_t header_end = table.find('\n');
  return header_end == std::string::npos ? std::string() : table.substr(header_end + 1);
}

}  // namespace hstsim::study
