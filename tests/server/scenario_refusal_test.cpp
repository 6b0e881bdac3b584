// One reading of a scenario (codec::load_scenario_request), so one refusal: the same bad scenario
// given to `hstsim run --scenario FILE` and to POST /api/scenario is refused with the same
// mistakes, field by field and word for word, in the same order.

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;

class ScenarioRefusal : public ServerFixture {
 protected:
  /// `hstsim run --scenario FILE` on `scenario`: its stderr lines without the "hstsim run: "
  /// prefix; the exit status must be 2 (bad input).
  std::vector<std::string> cli_refusal(const json& scenario) {
    const std::filesystem::path file = base_ / "bad.json";
    std::ofstream(file) << scenario.dump(2);
    const std::string cmd = std::string(HSTSIM_BIN) + " run --quiet --scenario " + file.string() + " --out " +
                            (base_ / "out").string() + " 2>&1 >/dev/null";
    std::string err;
    FILE* p = popen(cmd.c_str(), "r");
    char buf[4096];
    while (p && std::fgets(buf, sizeof buf, p)) err += buf;
    const int st = pclose(p);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2) << err;
    std::vector<std::string> lines;
    std::istringstream in(err);
    const std::string prefix = "hstsim run: ";
    for (std::string line; std::getline(in, line);) {
      EXPECT_EQ(line.rfind(prefix, 0), 0u) << line;
      lines.push_back(line.substr(prefix.size()));
    }
    return lines;
  }

  /// POST /api/scenario with `scenario`: every error of the 400 answer as "field: message".
  std::vector<std::string> http_refusal(const json& scenario) {
    const Reply r = post("/api/scenario", scenario);
    EXPECT_EQ(r.status, 400) << r.body;
    const json body = json::parse(r.body, nullptr, false);
    const json list = body.contains("errors") ? body["errors"] : json::array({body["error"]});
    std::vector<std::string> lines;
    for (const json& e : list) {
      const std::string field = e.value("field", ""), message = e.value("message", "");
      lines.push_back(field.empty() ? message : field + ": " + message);
    }
    return lines;
  }
};

TEST_F(ScenarioRefusal, TheCommandLineAndTheRestApiRefuseAScenarioAlike) {
  start();
  const std::vector<json> bad = {
      {{"duration", -1}, {"train", {{"motors", 0}}}},                      // several mistakes, in reading order
      {{"controller", {{"kind", "lqr"}}}},                                 // an unknown kind
      {{"compare", json::array({"pid", "lqr", {{"name", "pid"}}})}},       // a comparison's entries
      {{"compare", json::array()}},                                        // an empty list
      {{"faults", json::array({{{"motor", 99}, {"from", 1}}})}},          // a mistake the engine's validate finds
  };
  for (const json& scenario : bad) {
    const std::vector<std::string> cli = cli_refusal(scenario);
    EXPECT_FALSE(cli.empty()) << scenario.dump();
    EXPECT_EQ(cli, http_refusal(scenario)) << scenario.dump();
  }
}

}  // namespace
}  // namespace hstsim::testing_client
