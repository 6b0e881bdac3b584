#pragma once
// The hstsim binary run as a user runs it (popen, or on a pseudo-terminal), for the tests of its
// commands.

#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cli_test {

struct Result {
  int status = -1;
  std::string err;  // stderr
};

/// Runs the hstsim binary with `args`, capturing what `redirect` leaves on the pipe.
inline Result run_hstsim(const std::string& args, const char* redirect) {
  const std::string cmd = std::string(HSTSIM_BIN) + " " + args + redirect;
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) r.err += buf;
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// Runs the hstsim binary with `args`, capturing stderr.
inline Result hstsim(const std::string& args) { return run_hstsim(args, " 2>&1 >/dev/null"); }

/// What the hstsim binary drew on a pseudo-terminal: its exit status and every byte it wrote.
/// `no_terminal` says the machine cannot open one (a chroot without /dev/pts): that is the
/// machine's limit, which the caller reports as a skip, not a result.
struct Screen {
  bool no_terminal = false;
  std::string why;
  int status = -1;
  std::string text;
};

/// Runs the hstsim binary with `args` on a pseudo-terminal, as at a user's terminal, with
/// `path_prefix` (when given) put in front of PATH, and reads all it draws until it ends.
inline Screen run_on_terminal(std::vector<std::string> args, const std::string& path_prefix = "") {
  Screen s;
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) {
    s.no_terminal = errno == ENOENT || errno == ENODEV || errno == ENXIO;
    s.why = std::string("no pseudo-terminal can be opened here (forkpty: ") + std::strerror(errno) + ")";
    return s;
  }
  if (pid == 0) {
    if (!path_prefix.empty()) {
      const std::string path = path_prefix + ":" + std::getenv("PATH");
      ::setenv("PATH", path.c_str(), 1);
    }
    std::string bin = HSTSIM_BIN;
    std::vector<char*> argv{bin.data()};
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(HSTSIM_BIN, argv.data());
    _exit(127);
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = read(master, buf, sizeof buf);
    if (n <= 0) break;  // EIO once the child has gone
    s.text.append(buf, static_cast<std::size_t>(n));
  }
  int st = 0;
  waitpid(pid, &st, 0);
  close(master);
  s.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return s;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fixture with a directory of its own per test (its suite and name and the process in the
/// path, so that parallel runs do not meet), empty at the start and removed at the end.
/// Create = false: the directory does not exist at the start (a command is to make it).
template <bool Create = true>
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("hstsim_" + std::string(t->test_suite_name()) + "_" + std::to_string(::getpid()) + "_" + t->name());
    std::filesystem::remove_all(dir_);
    if (Create) std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

}  // namespace cli_test
