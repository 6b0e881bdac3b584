// trace.csv as the codec writes it, called directly: the header, the number forms, a row per
// sample, and write errors reported instead of a silently short file.

#include "server/codec/trace_csv.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/runtime/headless_run.hpp"
#include "paper_cases.hpp"

namespace hstsim::codec {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(TraceCsv, HeaderStartsWithTheColumnsScriptsRelyOnAndEndsWithXi) {
  const std::string h = trace_csv_header(2);
  EXPECT_EQ(h.rfind("t,x,v,xm,vm,e,ev,F,nu0,", 0), 0u) << h;
  EXPECT_EQ(h.substr(h.size() - 8), ",xi0,xi1");
  EXPECT_EQ(trace_csv_header(0).find("xi"), std::string::npos);
}

TEST(TraceCsv, XiColumnsFollowTheFailureCompensation) {
  ControllerSpec c;
  c.failure_compensation = true;
  c.basis = {constant_signal(1.0), constant_signal(2.0)};
  EXPECT_EQ(trace_xi_columns(c), 3);
  c.failure_compensation = false;
  EXPECT_EQ(trace_xi_columns(c), 0);
}

TEST(TraceCsv, RowsPrintTimeShortAndValuesAsRoundTripDoubles) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 0.5;
  const int n_xi = trace_xi_columns(sc.controller);
  std::vector<Sample> samples;
  std::string csv;
  runtime::run_headless(sc, [&](const Simulation& sim) {
    samples.push_back(sim.sample());
    append_trace_csv_row(csv, samples.back(), n_xi);
  });
  std::istringstream in(csv);
  std::string line;
  std::size_t row = 0;
  const std::string header = trace_csv_header(n_xi);
  const std::size_t columns = std::count(header.begin(), header.end(), ',') + 1;
  while (std::getline(in, line)) {
    ASSERT_LT(row, samples.size());
    EXPECT_EQ(static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1, columns) << line;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    const Sample& s = samples[row];
    if (row == 3) {
      EXPECT_EQ(cells[0], "0.3");  // not 0.30000000000000004
    }
    // Every value reads back to the same double.
    EXPECT_EQ(std::stod(cells[1]), s.p.x);
    EXPECT_EQ(std::stod(cells[5]), s.p.e);
    EXPECT_EQ(std::stod(cells[7]), s.p.F);
    EXPECT_EQ(cells[11], std::to_string(s.mode + 1));
    ++row;
  }
  EXPECT_EQ(row, samples.size());
  EXPECT_EQ(row, 6u);
}

TEST(TraceCsv, NaNIsWrittenAsNan) {
  Sample s;
  s.healthy_est = std::nan("");
  std::string row;
  append_trace_csv_row(row, s, 0);
  EXPECT_NE(row.find(",nan,"), std::string::npos) << row;
}

TEST(TraceCsv, FileHasTheHeaderThenTheRows) {
  const fs::path path = fs::temp_directory_path() / ("hstsim_trace_csv_" + std::to_string(::getpid()) + ".csv");
  {
    TraceCsvFile f(path.string(), 1);
    Sample s;
    s.xi = {7.0};
    f.write(s);
    f.write(s);
    f.close();
  }
  std::string expected = trace_csv_header(1) + "\n";
  Sample s;
  s.xi = {7.0};
  append_trace_csv_row(expected, s, 1);
  append_trace_csv_row(expected, s, 1);
  EXPECT_EQ(slurp(path), expected);
  fs::remove(path);
}

TEST(TraceCsv, AFileThatCannotBeCreatedIsNamed) {
  try {
    TraceCsvFile f("/nonexistent-dir/trace.csv", 0);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/trace.csv"), std::string::npos) << e.what();
  }
}

TEST(TraceCsv, AFailedWriteIsAnErrorNotAShortFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  TraceCsvFile f("/dev/full", 2);
  Sample s;
  for (int i = 0; i < 10000; ++i) f.write(s);  // more than the stdio buffer
  try {
    f.close();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hstsim::codec
