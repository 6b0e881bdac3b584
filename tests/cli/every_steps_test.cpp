// `hstsim run --every-steps` against GET /api/trace's every_steps: the same values refused in the
// same words, and the same values taken.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include "engine/core/error.hpp"
#include "hstsim_process.hpp"
#include "server/http/trace_query.hpp"

namespace {

namespace fs = std::filesystem;

/// What GET /api/trace?format=csv&every_steps=VALUE answers: the refusal's message ("" if none).
std::string http_refusal(const std::string& value) {
  hstsim::http::HttpRequest req;
  req.method = "GET";
  req.query = {{"format", "csv"}, {"every_steps", value}};
  try {
    (void)hstsim::http::trace_query_from(req);
  } catch (const hstsim::Refusal& e) {
    return e.errors().front().message;
  }
  return "";
}

class EverySteps : public cli_test::ScratchDirTest<false> {
 protected:
  cli_test::Result run(const std::string& every) const {
    return cli_test::hstsim("run --quiet --scenario paper-case2 --duration 3 --every-steps " + every + " --out " + dir_.string());
  }
};

TEST_F(EverySteps, TheRunRefusesWhatTheTraceQueryRefusesInItsWords) {
  for (const char* value : {"0", "2e9", "1.5", "-3", "x"}) {
    SCOPED_TRACE(value);
    const std::string http = http_refusal(value);
    ASSERT_FALSE(http.empty());
    const cli_test::Result r = run(value);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err, "hstsim: --every-steps: " + http + " (see hstsim --help)\n");
    EXPECT_FALSE(fs::exists(dir_ / "trace.csv"));
  }
}

TEST_F(EverySteps, TheRunTakesWhatTheTraceQueryTakes) {
  // 1e3 is 1000 steps of the preset's 1 ms: a row a second.
  ASSERT_EQ(http_refusal("1e3"), "");
  const cli_test::Result r = run("1e3");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream trace(cli_test::slurp(dir_ / "trace.csv"));
  std::string line;
  int rows = 0;
  while (std::getline(trace, line)) ++rows;
  EXPECT_EQ(rows, 1 + 4);  // the header, t = 0, 1, 2, 3
}

}  // namespace
