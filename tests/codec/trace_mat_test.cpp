// A trace written as a MAT file and read back with matio's C API holds, column for column, the
// very doubles its CSV prints: every column but t compared bit for bit with the CSV cell read back
// (the CSV prints shortest round-trip digits), t compared as the CSV prints it (12 significant
// digits, from the full double the MAT file keeps). Plus the units, descriptions and metadata a
// MATLAB user finds beside the columns. v5 always; v7.3 where this matio has HDF5.

#include <gtest/gtest.h>
#include <matio.h>

#include <filesystem>

#include "engine/runtime/headless_run.hpp"
#include "server/codec/csv_fields.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/codec/trace_csv.hpp"
#include "server/codec/trace_mat.hpp"
#include "tests/lib/mat_read.hpp"

namespace hstsim::codec {
namespace {

using testing_mat::mat_text;
using testing_mat::mat_holds_trace_csv;

void check_file(MatVersion version) {
  Scenario sc = load_scenario("paper-case3");
  sc.duration = 60;  // through the first faults of the preset
  const int xi = xi_size(sc.controller);
  std::string csv = trace_csv_header(xi) + "\n";
  TraceTable table(xi);
  runtime::run_headless_rows(sc, [&](const LightSample& row, const Simulation&) {
    append_trace_csv_row(csv, row, xi);
    table.append(row);
  }, {7});  // every 7 steps: not the output grid either
  const std::string path = (std::filesystem::temp_directory_path() / ("hstsim_trace_mat_test_" + std::to_string(::getpid()) + ".mat")).string();
  write_trace_mat(path, table, {sc.name, sc.dt, trace_spacing_text(sc, 7), "test", "9.9.9"}, version);

  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(mat, nullptr);
  EXPECT_EQ(Mat_GetVersion(mat), version == MatVersion::v73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
  const std::string header = trace_csv_header(xi);
  const std::vector<std::string> names = split_csv_line(header);
  std::size_t compared = 0;
  EXPECT_TRUE(mat_holds_trace_csv(mat, csv, compared));
  EXPECT_GT(table.rows(), 8000u);
  EXPECT_EQ(compared, table.rows() * names.size());

  matvar_t* units = Mat_VarRead(mat, "units");
  matvar_t* descr = Mat_VarRead(mat, "description");
  ASSERT_NE(units, nullptr);
  ASSERT_NE(descr, nullptr);
  for (const std::string& name : names)
    EXPECT_NE(mat_text(Mat_VarGetStructFieldByName(descr, name.c_str(), 0)), "<not text>") << name;
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(units, "F", 0)), "N");
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(units, "v", 0)), "m/s");
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(units, "mode", 0)), "");
  Mat_VarFree(units);
  Mat_VarFree(descr);

  matvar_t* meta = Mat_VarRead(mat, "metadata");
  ASSERT_NE(meta, nullptr);
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(meta, "scenario", 0)), "paper-case3");
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(meta, "hstsim_version", 0)), "9.9.9");
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(meta, "columns", 0)), header);
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(meta, "spacing", 0)), "every 7 steps of dt = 0.001 s");
  const matvar_t* dt = Mat_VarGetStructFieldByName(meta, "dt", 0);
  ASSERT_NE(dt, nullptr);
  EXPECT_EQ(*static_cast<const double*>(dt->data), 0.001);
  Mat_VarFree(meta);
  Mat_Close(mat);
  std::filesystem::remove(path);
}

TEST(TraceMat, V5HoldsTheCsvsValues) { check_file(MatVersion::v5); }

TEST(TraceMat, V73HoldsTheCsvsValues) {
  if (!mat_v73_available()) GTEST_SKIP() << "this matio has no HDF5: no MAT v7.3";
  check_file(MatVersion::v73);
}

// A plugin law's diagnostic channels (TraceShape) go into the file as the CSV names them, after
// the trace's own columns: values set here on each row of a real run.
TEST(TraceMat, DiagnosticChannelsFollowTheCsv) {
  Scenario sc = load_scenario("paper-case1");
  sc.duration = 5;
  TraceShape shape(xi_size(sc.controller));
  shape.diagnostics = {"s", "gain_in_use"};
  std::string csv = trace_csv_header(shape) + "\n";
  TraceTable table(shape);
  runtime::run_headless_rows(sc, [&](const LightSample& in, const Simulation&) {
    LightSample row = in;
    row.c[LightSample::diag0] = 2.0 * row.c[LightSample::t] + 0.1;
    row.c[LightSample::diag0 + 1] = -row.c[LightSample::x] / 3.0;
    append_trace_csv_row(csv, row, shape);
    table.append(row);
  });
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.substr(header.size() - 24), ",diag_s,diag_gain_in_use");
  const std::string path = (std::filesystem::temp_directory_path() / ("hstsim_trace_mat_diag_" + std::to_string(::getpid()) + ".mat")).string();
  write_trace_mat(path, table, {sc.name, sc.dt, trace_spacing_text(sc, 0), "test", "9.9.9"}, MatVersion::v5);
  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(mat, nullptr);
  std::size_t compared = 0;
  EXPECT_TRUE(mat_holds_trace_csv(mat, csv, compared));
  EXPECT_EQ(compared, table.rows() * split_csv_line(header).size());
  matvar_t* units = Mat_VarRead(mat, "units");
  ASSERT_NE(units, nullptr);
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(units, "diag_s", 0)), "");
  matvar_t* meta = Mat_VarRead(mat, "metadata");
  ASSERT_NE(meta, nullptr);
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(meta, "columns", 0)), header);
  Mat_VarFree(units);
  Mat_VarFree(meta);
  Mat_Close(mat);
  std::filesystem::remove(path);
}

TEST(TraceMat, VersionIsNamed) {
  EXPECT_THROW(parse_mat_version("7", "--mat-version"), Refusal);
  EXPECT_EQ(parse_mat_version("7.3", "x"), MatVersion::v73);
}

}  // namespace
}  // namespace hstsim::codec
