// A trace written as a MAT file and read back with matio's C API holds, column for column, the
// very doubles its CSV prints: every column but t compared bit for bit with the CSV cell read back
// (the CSV prints shortest round-trip digits), t compared as the CSV prints it (12 significant
// digits, from the full double the MAT file keeps). Plus the units, descriptions and metadata a
// MATLAB user finds beside the columns. v5 always; v7.3 where this matio has HDF5.

#include <gtest/gtest.h>
#include <matio.h>

#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "engine/runtime/headless_run.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/codec/trace_csv.hpp"
#include "server/codec/trace_mat.hpp"

namespace hstsim::codec {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

std::string char_text(const matvar_t* v) {
  if (!v || v->class_type != MAT_C_CHAR) return "<not text>";
  // v5 keeps our UTF-8 bytes; v7.3 (HDF5) text reads back as 16-bit code units, as MATLAB stores it.
  const std::size_t n = v->nbytes / v->data_size;
  if (v->data_size == 1) return std::string(static_cast<const char*>(v->data), n);
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += static_cast<char>(static_cast<const std::uint16_t*>(v->data)[i]);
  return out;
}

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
  std::stringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  const std::vector<std::string> names = split(header);
  std::vector<std::vector<std::string>> cells;
  for (std::string line; std::getline(lines, line);) cells.push_back(split(line));
  ASSERT_GT(cells.size(), 8000u);

  matvar_t* units = Mat_VarRead(mat, "units");
  matvar_t* descr = Mat_VarRead(mat, "description");
  ASSERT_NE(units, nullptr);
  ASSERT_NE(descr, nullptr);
  std::size_t compared = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    matvar_t* v = Mat_VarRead(mat, names[k].c_str());
    ASSERT_NE(v, nullptr) << names[k];
    ASSERT_EQ(v->class_type, MAT_C_DOUBLE) << names[k];
    ASSERT_EQ(v->rank, 2);
    ASSERT_EQ(v->dims[0], cells.size()) << names[k];
    ASSERT_EQ(v->dims[1], 1u) << names[k];
    const double* d = static_cast<const double*>(v->data);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string& cell = cells[i][k];
      if (k == 0) {
        char buf[32];
        auto r = std::to_chars(buf, buf + sizeof buf, d[i], std::chars_format::general, 12);
        ASSERT_EQ(std::string(buf, r.ptr), cell) << "t, row " << i;
      } else if (cell == "nan") {
        ASSERT_TRUE(std::isnan(d[i])) << names[k] << ", row " << i;
      } else {
        const double back = std::strtod(cell.c_str(), nullptr);
        ASSERT_EQ(std::memcmp(&back, &d[i], sizeof back), 0) << names[k] << ", row " << i << ": " << cell;
      }
      ++compared;
    }
    Mat_VarFree(v);
    EXPECT_NE(char_text(Mat_VarGetStructFieldByName(descr, names[k].c_str(), 0)), "<not text>") << names[k];
  }
  EXPECT_EQ(compared, cells.size() * names.size());
  EXPECT_EQ(char_text(Mat_VarGetStructFieldByName(units, "F", 0)), "N");
  EXPECT_EQ(char_text(Mat_VarGetStructFieldByName(units, "v", 0)), "m/s");
  EXPECT_EQ(char_text(Mat_VarGetStructFieldByName(units, "mode", 0)), "");
  Mat_VarFree(units);
  Mat_VarFree(descr);

  matvar_t* meta = Mat_VarRead(mat, "metadata");
  ASSERT_NE(meta, nullptr);
  EXPECT_EQ(char_text(Mat_VarGetStructFieldByName(meta, "scenario", 0)), "paper-case3");
  EXPECT_EQ(char_text(Mat_VarGetStructFieldByName(meta, "hstsim_version", 0)), "9.9.9");
  EXPECT_EQ(char_text(Mat_VarGetStructFieldByName(meta, "columns", 0)), header);
  EXPECT_EQ(char_text(Mat_VarGetStructFieldByName(meta, "spacing", 0)), "every 7 steps of dt = 0.001 s");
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

TEST(TraceMat, VersionIsNamed) {
  EXPECT_THROW(parse_mat_version("7", "--mat-version"), CodecError);
  EXPECT_EQ(parse_mat_version("7.3", "x"), MatVersion::v73);
}

}  // namespace
}  // namespace hstsim::codec
