// A plugin law's diagnostic channels (engine/plugin/hstsim_controller.h) through the binary:
// trace.csv gains the columns diag_<name> with the values the law computes (recomputed here from
// the trace's own columns), the trajectory is the same as without them, and each wrong
// declaration is refused at load naming the channel.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "hstsim_process.hpp"

namespace {

namespace fs = std::filesystem;

using namespace cli_test;

class PluginDiagnostics : public cli_test::ScratchDirTest<true> {
 protected:
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream cells(line);
  std::string cell;
  while (std::getline(cells, cell, ',')) out.push_back(cell);
  return out;
}

/// trace.csv as its header and its rows of numbers.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

Csv read_csv(const fs::path& file) {
  std::istringstream in(slurp(file));
  std::string line;
  Csv csv;
  std::getline(in, line);
  csv.header = split(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const std::string& cell : split(line)) row.push_back(std::stod(cell));
    csv.rows.push_back(row);
  }
  return csv;
}

/// The trace without its diag_ columns (they come last).
std::string without_diagnostics(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  std::size_t keep = std::string::npos;  // the columns before the first diag_ one
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    if (keep == std::string::npos)
      for (keep = 0; keep < cells.size() && cells[keep].rfind("diag_", 0) != 0;) ++keep;
    for (std::size_t i = 0; i < keep && i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
    out += "\n";
  }
  return out;
}

// The pid with its integral, instant and stage as channels: the built-in pid's trajectory, the
// channels at the row's step point (stage 0, t of the row) and the integral of -e over the rows.
TEST_F(PluginDiagnostics, ChannelsLandInTraceCsvWithTheLawsValues) {
  const std::string run = "run --quiet --scenario paper-case2 --duration 20 --every-steps 1 --out ";
  Result r = hstsim(run + (dir_ / "builtin").string() + " --controller pid");
  ASSERT_EQ(r.status, 0) << r.err;
  r = hstsim(run + (dir_ / "plugin").string() + " --controller plugin:" + PID_DIAGNOSTICS_PLUGIN);
  ASSERT_EQ(r.status, 0) << r.err;

  const std::string builtin = slurp(dir_ / "builtin" / "trace.csv");
  const std::string plugin = slurp(dir_ / "plugin" / "trace.csv");
  EXPECT_EQ(builtin.substr(0, builtin.find('\n')) + ",diag_integral,diag_t_seen,diag_stage",
            plugin.substr(0, plugin.find('\n')));
  // Recording the channels changes nothing of the run.
  EXPECT_TRUE(without_diagnostics(plugin) == builtin) << "the trajectory differs from the built-in pid's";

  const Csv csv = read_csv(dir_ / "plugin" / "trace.csv");
  const int t = csv.column("t"), e = csv.column("e");
  const int integral = csv.column("diag_integral"), t_seen = csv.column("diag_t_seen"), stage = csv.column("diag_stage");
  ASSERT_GE(integral, 0);
  ASSERT_EQ(csv.rows.size(), 20001u);
  double trapezoid = 0.0;  // of I' = -e over the rows (dt = 1 ms): within O(dt^2) of RK4's integral
  double worst = 0.0;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const std::vector<double>& row = csv.rows[i];
    EXPECT_NEAR(row[static_cast<std::size_t>(t_seen)], row[static_cast<std::size_t>(t)], 1e-11) << i;
    EXPECT_EQ(row[static_cast<std::size_t>(stage)], 0.0) << i;
    if (i > 0) {
      const std::vector<double>& prev = csv.rows[i - 1];
      const double h = row[static_cast<std::size_t>(t)] - prev[static_cast<std::size_t>(t)];
      trapezoid -= 0.5 * h * (row[static_cast<std::size_t>(e)] + prev[static_cast<std::size_t>(e)]);
    }
    worst = std::max(worst, std::abs(row[static_cast<std::size_t>(integral)] - trapezoid));
  }
  EXPECT_EQ(csv.rows[0][static_cast<std::size_t>(integral)], 0.0);
  EXPECT_NE(csv.rows.back()[static_cast<std::size_t>(integral)], 0.0);
  EXPECT_LT(worst, 1e-6) << "the integral channel is not the integral of -e";
}

// The sliding-mode example's channels, recomputed from the row's e and ev: s = ev + lambda e and
// sat(s / phi) with its default lambda = 0.5 1/s and phi = 0.1 m/s.
TEST_F(PluginDiagnostics, SlidingModeRecordsItsSlidingVariable) {
  const Result r = hstsim("run --quiet --scenario paper-case2 --duration 30 --controller plugin:" +
                          std::string(SLIDING_MODE_PLUGIN) + " --out " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv csv = read_csv(dir_ / "out" / "trace.csv");
  const int e = csv.column("e"), ev = csv.column("ev"), s = csv.column("diag_s"), sat = csv.column("diag_sat");
  ASSERT_GE(s, 0);
  ASSERT_GE(sat, 0);
  EXPECT_GE(csv.column("diag_equivalent"), 0);
  for (const std::vector<double>& row : csv.rows) {
    const double expected = row[static_cast<std::size_t>(ev)] + 0.5 * row[static_cast<std::size_t>(e)];
    EXPECT_NEAR(row[static_cast<std::size_t>(s)], expected, 1e-12 * (1.0 + std::abs(expected)));
    EXPECT_NEAR(row[static_cast<std::size_t>(sat)], std::clamp(expected / 0.1, -1.0, 1.0), 1e-9);
  }
  EXPECT_FALSE(csv.rows.empty());
}

struct BadDeclaration {
  const char* library;
  const char* words;
};

TEST_F(PluginDiagnostics, WrongDeclarationsAreRefusedAtLoadNamingTheChannel) {
  for (const BadDeclaration& b : {BadDeclaration{BAD_DIAGNOSTICS_1_PLUGIN, "diagnostic channel 1 has no name"},
                                  BadDeclaration{BAD_DIAGNOSTICS_2_PLUGIN, "diagnostic channel 1 \"sat-term\": a name is a C identifier"},
                                  BadDeclaration{BAD_DIAGNOSTICS_3_PLUGIN, "diagnostic channel 1 \"s\" repeats the name of channel 0"},
                                  BadDeclaration{BAD_DIAGNOSTICS_4_PLUGIN, "diagnostic channel 0 \"nu0\" has the name of a trace column"},
                                  BadDeclaration{BAD_DIAGNOSTICS_5_PLUGIN, "declares 5 diagnostic channels: 0..4"}}) {
    const Result r = hstsim("run --quiet --scenario paper-case2 --controller plugin:" + std::string(b.library) + " --out " +
                            (dir_ / "out").string());
    EXPECT_EQ(r.status, 2) << b.library << ": " << r.err;
    EXPECT_NE(r.err.find("controller.plugin.library"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(b.words), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << b.library;
  }
}

}  // namespace
