#include "server/study/slurm_array.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "server/study/campaign_directory.hpp"
#include "server/study/text_file.hpp"

extern char** environ;

namespace hstsim::study {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of("\r\n \t");
  if (end == std::string::npos) return "";
  const std::size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

/// A child process with stdin from /dev/null and stdout, stderr into files; `env` added to ours.
pid_t spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> kept;
  for (char** e = environ; *e; ++e) {
    const std::string var = *e;
    bool replaced = false;
    for (const std::string& v : env) replaced = replaced || var.compare(0, v.find('=') + 1, v, 0, v.find('=') + 1) == 0;
    if (!replaced) kept.push_back(var);
  }
  kept.insert(kept.end(), env.begin(), env.end());
  std::vector<char*> envp;
  for (const std::string& v : kept) envp.push_back(const_cast<char*>(v.c_str()));
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

/// The exit status of `pid`, polled so that a raised `stop` is seen within 0.1 s: then the
/// child gets SIGTERM, is reaped, and the result is empty.
std::optional<int> wait_for(pid_t pid, const std::atomic<bool>* stop) {
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    if (stop && stop->load()) {
      kill(pid, SIGTERM);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace

std::string run_campaign_on_slurm(const SlurmArray& slurm, const Campaign& campaign, const std::string& dir_name,
                                  const std::atomic<bool>* stop, const codec::PluginLoader& plugins) {
  const fs::path dir = fs::absolute(dir_name);
  // A directory left by an earlier, unfinished attempt (a failed task, a stop) is started over:
  // its shards may be of another shard count or candidate.
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_text_file((dir / "campaign.json").string(), campaign_spec_to_json(campaign.spec(), campaign.total()).dump(2) + "\n");
  const std::uint64_t shards = std::max<std::uint64_t>(1, std::min(slurm.shards, campaign.total()));

  std::vector<std::string> argv = {slurm.sbatch, "--parsable", "--wait", "--array=0-" + std::to_string(shards - 1),
                                   "--chdir=" + dir.string(), "--export=ALL"};
  argv.insert(argv.end(), slurm.sbatch_options.begin(), slurm.sbatch_options.end());
  argv.push_back(slurm.script);
  const std::vector<std::string> env = {"CAMPAIGN=" + (dir / "campaign.json").string(), "RESULTS=" + dir.string(),
                                        "HSTSIM=" + slurm.hstsim};
  const pid_t pid = spawn(argv, env, dir / "sbatch.out", dir / "sbatch.err");
  const std::optional<int> rc = wait_for(pid, stop);
  // --parsable prints "id" or "id;cluster" as soon as the job is queued.
  std::string job = last_line(read_text(dir / "sbatch.out"));
  job = job.substr(0, job.find(';'));
  // Ctrl-C reaches sbatch too (one process group), which then ends on its own: stopped either way.
  if (!rc || (stop && stop->load())) {
    if (!job.empty()) {
      const pid_t c = spawn({slurm.scancel, job}, {}, dir / "scancel.out", dir / "scancel.err");
      wait_for(c, nullptr);
    }
    throw SlurmInterrupted{};
  }
  const std::string what = job.empty() ? "sbatch of " + slurm.script + " in " + dir.string()
                                       : "Slurm job " + job + " (" + std::to_string(shards) + " array tasks of " + slurm.script +
                                             " in " + dir.string() + ")";
  if (*rc != 0) {
    std::string m = what + " failed: sbatch --wait exited " + std::to_string(*rc);
    const std::string said = last_line(read_text(dir / "sbatch.err"));
    if (!said.empty()) m += " (" + said + ")";
    for (std::uint64_t k = 0; k < shards && !job.empty(); ++k) {
      const fs::path out = dir / ("hstsim-shard-" + job + "_" + std::to_string(k) + ".out");
      const std::string tail = last_line(read_text(out));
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
  const std::string table = read_text(fs::path(merged) / "results.csv");
  const std::size_t header_end = table.find('\n');
  return header_end == std::string::npos ? std::string() : table.substr(header_end + 1);
}

}  // namespace hstsim::study
