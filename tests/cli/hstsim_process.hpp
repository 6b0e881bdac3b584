#pragma once
// The hstsim binary run as a user runs it (popen), for the tests of its commands.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace cli_test
