// The one trace CSV, called directly: the header, the number forms, a row per sample, the live
// history written by the same code with the same header, and write errors reported instead of a
// silently short file.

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

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  return cells;
}

TEST(TraceCsv, HeaderStartsWithTheColumnsScriptsRelyOnAndEndsWithTheRunsXi) {
  EXPECT_EQ(trace_csv_header(2),
            "t,x,v,xm,vm,e,ev,F,nu0,z2,am,mode,healthy,healthy_est,rho_h,rho_true,lambda,V2,dbar,xi0,xi1");
  EXPECT_EQ(trace_csv_header(0), "t,x,v,xm,vm,e,ev,F,nu0,z2,am,mode,healthy,healthy_est,rho_h,rho_true,lambda,V2,dbar");
  const std::string all = trace_csv_header(LightSample::kMaxXi);
  EXPECT_EQ(all.substr(all.size() - 4), ",xi6");
}

TEST(TraceCsv, XiColumnsFollowTheFailureCompensation) {
  ControllerSpec c;
  c.failure_compensation = true;
  c.basis = {constant_signal(1.0), constant_signal(2.0)};
  EXPECT_EQ(xi_size(c), 3);
  c.failure_compensation = false;
  EXPECT_EQ(xi_size(c), 0);
}

TEST(TraceCsv, RowsPrintTimeShortAndValuesAsRoundTripDoubles) {
  Scenario sc = fixtures::paper_case(2);
  sc.duration = 0.5;
  const int xi = xi_size(sc.controller);
  std::vector<LightSample> samples;
  std::string csv;
  runtime::run_headless(sc, [&](const Simulation& sim) {
    samples.emplace_back();
    sim.light_sample(samples.back());
    append_trace_csv_row(csv, samples.back(), xi);
  });
  std::istringstream in(csv);
  std::string line;
  std::size_t row = 0;
  const std::size_t columns = split(trace_csv_header(xi)).size();
  while (std::getline(in, line)) {
    ASSERT_LT(row, samples.size());
    const std::vector<std::string> cells = split(line);
    ASSERT_EQ(cells.size(), columns) << line;
    if (row == 3) {
      EXPECT_EQ(cells[0], "0.3");  // not 0.30000000000000004
    }
    // Every value reads back to the same double (NaN as nan).
    for (std::size_t k = 1; k < columns; ++k) {
      const double v = samples[row].c[k];
      if (std::isnan(v)) {
        EXPECT_EQ(cells[k], "nan") << LightSample::name(static_cast<int>(k));
      } else {
        EXPECT_EQ(std::stod(cells[k]), v) << LightSample::name(static_cast<int>(k)) << " row " << row;
      }
    }
    ++row;
  }
  EXPECT_EQ(row, 6u);
}

TEST(TraceCsv, TheHistoryIsWrittenByTheSameRowsUnderTheSameHeader) {
  runtime::HistoryColumns h;
  h.xi = 2;
  LightSample a, b;
  for (int k = 0; k < LightSample::kChannels; ++k) {
    a.c[k] = 0.1 * k;
    b.c[k] = -1.0 / (k + 1);
  }
  a.c[LightSample::healthy_est] = std::nan("");
  for (const LightSample* s : {&a, &b})
    for (int k = 0; k < LightSample::kChannels; ++k) h.c[k].push_back(s->c[k]);
  std::string expected = trace_csv_header(2) + "\n";
  append_trace_csv_row(expected, a, 2);
  append_trace_csv_row(expected, b, 2);
  EXPECT_EQ(history_to_csv(h), expected);
}

TEST(TraceCsv, FileHasTheHeaderThenTheRows) {
  const fs::path path = fs::temp_directory_path() / ("hstsim_trace_csv_" + std::to_string(::getpid()) + ".csv");
  LightSample s;
  s.c[LightSample::t] = 0.25;
  s.c[LightSample::xi0] = 7.0;
  {
    TraceCsvFile f(path.string(), 1);
    f.write(s);
    f.write(s);
    f.close();
  }
  std::string expected = trace_csv_header(1) + "\n";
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
  LightSample s;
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
