// results.mat read back with matio's C API holds results.csv value by value: every numeric
// column bit for bit the double its CSV cell reads back as (shortest round-trip text; an empty
// cell, as an invalid sample's metrics, is NaN), every text column cell for cell the CSV's text,
// under valid MATLAB names, with units, descriptions and the campaign's metadata. A campaign
// resumed after it finished, and one merged from shards, write it too, from results.csv alone.

#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <filesystem>

#include "server/codec/json_reader.hpp"
#include "server/codec/mat_writer.hpp"
#include "server/study/campaign_directory.hpp"
#include "server/study/results_file.hpp"
#include "server/study/results_mat.hpp"
#include "server/study/results_table.hpp"
#include "study_fixture.hpp"
#include "tests/lib/mat_read.hpp"

namespace hstsim::study {
namespace {

namespace fs = std::filesystem;
using testing_mat::mat_text;
using testing_mat::same_as_cell;

/// The small campaign with a word drawn too (a text column) and two controllers side by side.
CampaignSpec mat_spec(const std::string& mat_version = "5") {
  CampaignSpec s = test::small_spec(12);
  s.seed = 1;  // draws motor 17 of 16 for one sample: an invalid row, its metrics empty
  s.vary.push_back(parse_vary_argument("controller.switching.kind=choice(sign,sat)"));
  s.compare = nlohmann::json::array({"adaptive", "pid"});
  s.formats = {"csv", "mat"};
  s.mat_version = mat_version;
  return s;
}

BatchOptions one_job() {
  BatchOptions o;
  o.jobs = 1;
  return o;
}

struct Counts {
  std::size_t numbers = 0, texts = 0, nans = 0;
};

/// Every column of `dir`/results.csv against `dir`/results.mat.
Counts expect_mat_is_csv(const std::string& dir, int version) {
  Counts n;
  ResultsReader in((fs::path(dir) / "results.csv").string());
  const std::vector<std::string> header = split_csv_line(in.header());
  std::vector<std::vector<std::string>> rows;
  for (std::string line; in.next(line);) rows.push_back(split_csv_line(line));
  EXPECT_FALSE(rows.empty());
  mat_t* mat = Mat_Open((fs::path(dir) / "results.mat").c_str(), MAT_ACC_RDONLY);
  EXPECT_NE(mat, nullptr) << dir;
  if (!mat) return n;
  EXPECT_EQ(Mat_GetVersion(mat), version);
  matvar_t* meta = Mat_VarRead(mat, "metadata");
  matvar_t* units = Mat_VarRead(mat, "units");
  matvar_t* descr = Mat_VarRead(mat, "description");
  EXPECT_TRUE(meta && units && descr);
  if (!meta || !units || !descr) return n;
  matvar_t* columns = Mat_VarGetStructFieldByName(meta, "columns", 0);
  matvar_t* variables = Mat_VarGetStructFieldByName(meta, "variables", 0);
  EXPECT_TRUE(columns && variables && columns->class_type == MAT_C_CELL && variables->class_type == MAT_C_CELL);
  if (!columns || !variables) return n;
  EXPECT_EQ(columns->dims[1], header.size());
  EXPECT_EQ(variables->dims[1], header.size());
  for (std::size_t k = 0; k < header.size() && k < variables->dims[1]; ++k) {
    EXPECT_EQ(mat_text(Mat_VarGetCell(columns, static_cast<int>(k))), header[k]);
    const std::string name = mat_text(Mat_VarGetCell(variables, static_cast<int>(k)));
    EXPECT_EQ(name, codec::mat_valid_name(header[k]));
    EXPECT_NE(mat_text(Mat_VarGetStructFieldByName(descr, name.c_str(), 0)), "<not text>") << name;
    matvar_t* v = Mat_VarRead(mat, name.c_str());
    EXPECT_NE(v, nullptr) << name;
    if (!v) continue;
    EXPECT_EQ(v->dims[0], rows.size()) << name;
    EXPECT_EQ(v->dims[1], 1u) << name;
    if (v->dims[0] == rows.size() && v->class_type == MAT_C_DOUBLE) {
      const double* d = static_cast<const double*>(v->data);
      for (std::size_t i = 0; i < rows.size(); ++i) {
        EXPECT_TRUE(same_as_cell(d[i], rows[i][k], true)) << name << ", row " << i << ": the CSV has \"" << rows[i][k] << "\"";
        ++n.numbers;
        n.nans += std::isnan(d[i]) ? 1 : 0;
      }
    } else if (v->dims[0] == rows.size() && v->class_type == MAT_C_CELL) {
      for (std::size_t i = 0; i < rows.size(); ++i) {
        EXPECT_EQ(mat_text(Mat_VarGetCell(v, static_cast<int>(i))), rows[i][k]) << name << ", row " << i;
        ++n.texts;
      }
    } else {
      ADD_FAILURE() << name << " is neither a double vector nor a cell array of the table's length";
    }
    Mat_VarFree(v);
  }
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(units, "max_abs_F", 0)), "N");
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(units, "max_abs_e", 0)), "m");
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(meta, "scenario_source", 0)), "paper-case2");
  EXPECT_EQ(mat_text(Mat_VarGetStructFieldByName(meta, "seed", 0)), "1");
  const matvar_t* samples = Mat_VarGetStructFieldByName(meta, "samples", 0);
  EXPECT_TRUE(samples && *static_cast<const double*>(samples->data) == 12.0);
  Mat_VarFree(meta);
  Mat_VarFree(units);
  Mat_VarFree(descr);
  Mat_Close(mat);
  return n;
}

TEST(ResultsMatColumns, EveryMetricHasAUnitAndADescription) {
  for (const std::string& m : result_metric_columns()) EXPECT_NO_THROW(result_metric_info(m)) << m;
}

class ResultsMat : public test::TempDirTest {};

TEST_F(ResultsMat, HoldsTheCsvValueByValue) {
  const BatchResult r = start_campaign(mat_spec(), {}, dir("c"), one_job());
  ASSERT_TRUE(r.finished) << r.error;
  const Counts n = expect_mat_is_csv(dir("c"), MAT_FT_MAT5);
  // 24 rows (12 samples x 2 controllers): sample, three drawn numbers and 25 metrics as doubles;
  // the drawn word, controller, status and message as text.
  EXPECT_EQ(n.numbers, 24u * 29u);
  EXPECT_EQ(n.texts, 24u * 4u);
  EXPECT_GT(n.nans, 24u) << "diverged_at of finished rows and the metrics of invalid ones are NaN";
  const std::string csv = test::slurp(fs::path(dir("c")) / "results.csv");
  ASSERT_NE(csv.find(",invalid,"), std::string::npos) << "motor 17 of 16 makes invalid samples";
  // No line: the worst delay and stopping error are NaN in every row that ran.
  EXPECT_EQ(n.nans, 2u * 25u + 22u + 2u * 22u)
      << "the metrics of the invalid sample's two rows, diverged_at and the two stop figures of the others";
  ASSERT_NE(csv.find(",sat,"), std::string::npos);
}

TEST_F(ResultsMat, V73) {
  if (!codec::mat_v73_available()) {
    EXPECT_THROW(start_campaign(mat_spec("7.3"), {}, dir("c"), one_job()), Refusal);
    GTEST_SKIP() << "this matio has no HDF5: no MAT v7.3 (refused before anything runs)";
  }
  ASSERT_TRUE(start_campaign(mat_spec("7.3"), {}, dir("c"), one_job()).finished);
  expect_mat_is_csv(dir("c"), MAT_FT_MAT73);
}

TEST_F(ResultsMat, OnlyWhenAskedFor) {
  CampaignSpec s = mat_spec();
  s.formats = {"csv"};
  ASSERT_TRUE(start_campaign(s, {}, dir("c"), one_job()).finished);
  EXPECT_FALSE(fs::exists(fs::path(dir("c")) / "results.mat"));
  s.formats = {"csv", "xlsx"};
  EXPECT_THROW(start_campaign(s, {}, dir("d"), one_job()), Refusal);
  s.formats = {"mat"};
  s.mat_version = "7";
  EXPECT_THROW(start_campaign(s, {}, dir("d"), one_job()), Refusal);
}

TEST_F(ResultsMat, ResumedAndMergedCampaignsWriteItFromResultsCsv) {
  ASSERT_TRUE(start_campaign(mat_spec(), {}, dir("whole"), one_job()).finished);
  // A finished campaign resumed is finished again: results.mat comes back from results.csv.
  fs::remove(fs::path(dir("whole")) / "results.mat");
  ASSERT_TRUE(resume_campaign(dir("whole"), one_job()).finished);
  expect_mat_is_csv(dir("whole"), MAT_FT_MAT5);
  for (std::uint64_t k = 0; k < 2; ++k) {
    const BatchResult r = start_campaign(mat_spec(), {k, 2}, dir("shard" + std::to_string(k)), one_job());
    ASSERT_TRUE(r.complete) << r.error;
    EXPECT_FALSE(fs::exists(fs::path(dir("shard" + std::to_string(k))) / "results.mat"));
  }
  ASSERT_TRUE(merge_campaigns({dir("shard1"), dir("shard0")}, dir("merged"), {}).finished);
  expect_mat_is_csv(dir("merged"), MAT_FT_MAT5);
  EXPECT_EQ(test::slurp(fs::path(dir("merged")) / "results.mat"), test::slurp(fs::path(dir("whole")) / "results.mat"));
}

TEST_F(ResultsMat, TheFormatsAreRecordedInCampaignJson) {
  ASSERT_TRUE(start_campaign(mat_spec(), {}, dir("c"), one_job()).finished);
  const CampaignRecord rec = read_campaign_record(dir("c"));
  EXPECT_EQ(rec.spec.formats, (std::vector<std::string>{"csv", "mat"}));
  EXPECT_EQ(rec.spec.mat_version, "5");
}

}  // namespace
}  // namespace hstsim::study
