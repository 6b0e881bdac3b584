// The MAT writer's text pieces, read back with matio's C API: a text column is an n x 1 cell array
// of char rows (empty, comma and quote cells included), struct fields keep their kind (text,
// number, list of texts), and names that MATLAB would refuse are made valid as MATLAB makes them.

#include <gtest/gtest.h>
#include <matio.h>

#include <filesystem>

#include "server/codec/mat_writer.hpp"
#include "tests/lib/mat_read.hpp"

namespace hstsim::codec {
namespace {

using testing_mat::mat_text;

TEST(MatWriter, ValidNamesAsMatlabMakesThem) {
  EXPECT_EQ(mat_valid_name("max_abs_F"), "max_abs_F");
  EXPECT_EQ(mat_valid_name("faults[0].from"), "faults_0__from");
  EXPECT_EQ(mat_valid_name("0start"), "x0start");
  EXPECT_EQ(mat_valid_name("_x"), "x_x");
  EXPECT_EQ(mat_valid_name(""), "x");
  EXPECT_EQ(mat_valid_name(std::string(80, 'a')).size(), 63u);
}

void check_texts(MatVersion version) {
  const std::string path = (std::filesystem::temp_directory_path() / ("hstsim_mat_writer_test_" + std::to_string(::getpid()) + ".mat")).string();
  const std::vector<std::string> cells = {"finished", "", "a, \"quoted\" text", "diverged"};
  {
    MatWriter w(path, "test", version);
    w.texts("status", cells);
    w.structure("info", {{"name", std::string("campaign")}, {"seed", 7.0}, {"columns", std::vector<std::string>{"a", "b,c"}}});
    w.close();
  }
  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(mat, nullptr);
  matvar_t* status = Mat_VarRead(mat, "status");
  ASSERT_NE(status, nullptr);
  ASSERT_EQ(status->class_type, MAT_C_CELL);
  ASSERT_EQ(status->dims[0], cells.size());
  ASSERT_EQ(status->dims[1], 1u);
  for (std::size_t i = 0; i < cells.size(); ++i)
    EXPECT_EQ(mat_text(Mat_VarGetCell(status, static_cast<int>(i))), cells[i]) << i;
  Mat_VarFree(status);
  matvar_t* info = Mat_VarRead(mat, "info");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(info, "name", 0)), "campaign");
  const matvar_t* seed = Mat_VarGetStructFieldByName(info, "seed", 0);
  ASSERT_NE(seed, nullptr);
  EXPECT_EQ(*static_cast<const double*>(seed->data), 7.0);
  matvar_t* columns = Mat_VarGetStructFieldByName(info, "columns", 0);
  ASSERT_NE(columns, nullptr);
  ASSERT_EQ(columns->class_type, MAT_C_CELL);
  EXPECT_EQ(mat_text(Mat_VarGetCell(columns, 1)), "b,c");
  Mat_VarFree(info);
  Mat_Close(mat);
  std::filesystem::remove(path);
}

TEST(MatWriter, TextsAreCellArraysV5) { check_texts(MatVersion::v5); }

TEST(MatWriter, TextsAreCellArraysV73) {
  if (!mat_v73_available()) GTEST_SKIP() << "this matio has no HDF5: no MAT v7.3";
  check_texts(MatVersion::v73);
}

TEST(MatWriter, RefusesAnUnwritablePath) {
  EXPECT_THROW(MatWriter("/nonexistent-dir/x.mat", "test", MatVersion::v5), std::runtime_error);
}

}  // namespace
}  // namespace hstsim::codec
