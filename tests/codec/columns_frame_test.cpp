// The compact /ws encoding against its documented layout (tests/lib/columns_read.hpp reads it
// from the description, not from the writer): what is float64 and float32, the alignment that
// lets a browser read the columns in place, the values (exact for float64, the float32 rounding of
// each double otherwise, NaN kept), every run's columns under "K.CH", and a history cut into parts
// that join to the whole.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "server/codec/api_codec.hpp"
#include "server/codec/columns_frame.hpp"
#include "tests/codec/session_fixture.hpp"
#include "tests/lib/columns_read.hpp"

namespace hstsim::codec {
namespace {

using testing_columns::read_frame;

/// A history of `n` rows with values no float32 holds exactly.
runtime::HistoryColumns history(std::size_t n, int xi) {
  runtime::HistoryColumns h;
  h.xi = xi;
  h.resolution = 0.01;
  for (int k = 0; k < LightSample::channels(xi); ++k)
    for (std::size_t i = 0; i < n; ++i)
      h.c[k].push_back(k == LightSample::t ? 0.01 * static_cast<double>(i) : 48213.123456789 / (k + 1) + std::sqrt(2.0) * static_cast<double>(i));
  if (n > 3) h.c[LightSample::v2][3] = std::numeric_limits<double>::quiet_NaN();
  return h;
}

TEST(ColumnsFrame, TimeAndPositionsAreFloat64AndTheRestFloat32InPlaceReadableColumns) {
  const runtime::HistoryColumns h = history(37, 2);
  const std::string frame = columns_frame({{"type", "history"}, {"seq", 5}}, {{0, &h, 0}}, h.size());
  const auto f = read_frame(frame);
  EXPECT_EQ(f.header["type"], "history");
  EXPECT_EQ(f.header["seq"], 5);
  EXPECT_EQ(f.header["points"], 37);
  ASSERT_EQ(f.cols.size(), static_cast<std::size_t>(LightSample::channels(2)));
  for (int k = 0; k < LightSample::channels(2); ++k) {
    const std::string name = std::string("0.") + LightSample::name(k);
    const bool f64 = name == "0.t" || name == "0.x" || name == "0.xm";
    EXPECT_EQ(f.types.at(name), f64 ? "f64" : "f32") << name;
    const std::vector<double>& got = f.cols.at(name);
    ASSERT_EQ(got.size(), h.size()) << name;
    for (std::size_t i = 0; i < h.size(); ++i) {
      const double want = h.c[k][i];
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(got[i])) << name << "[" << i << "]";
      } else if (f64) {
        EXPECT_EQ(got[i], want) << name << "[" << i << "]";
      } else {
        EXPECT_EQ(got[i], static_cast<double>(static_cast<float>(want))) << name << "[" << i << "]";
        EXPECT_NE(got[i], want) << "the test's values must not be float32 already";
      }
    }
  }
  // 37 rows: float32 columns of odd length; the float64 ones come first, so every column is
  // aligned to its element size (read_frame checks), and no float64 follows a float32.
  for (const auto& [name, type] : f.types)
    if (type == "f64")
      for (const auto& [other, t2] : f.types)
        if (t2 == "f32") {
          EXPECT_LT(f.offsets.at(name), f.offsets.at(other)) << name << " after " << other;
        }
}

TEST(ColumnsFrame, ABatchCarriesTheFieldsOfItsJsonTwinInTheSameOrderAndTheSameSamples) {
  for (const std::vector<std::string>& names : {std::vector<std::string>{""}, {"adaptive", "fixed_gain", "pid"}}) {
    const auto info = testing_session::session(names, 7);
    const runtime::StreamBatch b = testing_session::batch(info, 5);
    const runtime::Snapshot snap = testing_session::snapshot(info);
    const std::string bin = batch_to_binary(samples_message(b, snap, 1765800000123.5));
    const nlohmann::json js = nlohmann::json::parse(batch_to_json(samples_message(b, snap, 1765800000123.5)));
    const auto f = read_frame(bin);
    // The header's first bytes are what a load generator scans for: type first, then seq and wall.
    EXPECT_EQ(bin.compare(8, 24, "{\"type\":\"samples\",\"seq\":"), 0) << bin.substr(8, 40);
    for (const char* k : {"type", "seq", "skipped", "wall", "epoch", "state"}) EXPECT_EQ(f.header[k], js[k]) << k;
    EXPECT_EQ(f.header["epoch"], 7);
    ASSERT_EQ(f.header["runs"].size(), names.size());
    ASSERT_EQ(js["runs"].size(), names.size());
    std::size_t columns = 0;
    for (std::size_t k = 0; k < names.size(); ++k) {
      nlohmann::json described = js["runs"][k];
      for (int ch = 0; ch < LightSample::channels(b.xi); ++ch) {
        const std::string name = std::to_string(k) + "." + LightSample::name(ch);
        const nlohmann::json& want = js["runs"][k][LightSample::name(ch)];
        ASSERT_TRUE(f.cols.count(name)) << name;
        const std::vector<double>& col = f.cols.at(name);
        ASSERT_EQ(col.size(), want.size()) << name;
        for (std::size_t i = 0; i < col.size(); ++i)  // JSON has 7 significant digits, float32 about 7.2
          EXPECT_NEAR(col[i], want[i].get<double>(), 1e-6 * std::abs(col[i])) << name << "[" << i << "]";
        described.erase(LightSample::name(ch));
        ++columns;
      }
      EXPECT_EQ(f.header["runs"][k], described) << "run " << k << ": the same object less its columns";
    }
    EXPECT_EQ(f.cols.size(), columns) << "no column beyond the runs'";
  }
}

TEST(ColumnsFrame, AHistoryInPartsJoinsToTheWholeRunByRunAndAnEmptyRunIsOnePart) {
  const auto info = testing_session::session({"adaptive", "pid", "fixed_gain"}, 3);
  const runtime::SessionHistories h = testing_session::histories(info, {1000, 300, 0});
  const auto parts = history_parts(h, 256);
  ASSERT_EQ(parts.size(), 4u + 2u + 1u);
  std::vector<std::vector<double>> t(3), e(3);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const auto f = read_frame(*parts[p]);
    const std::size_t run = p < 4 ? 0 : p < 6 ? 1 : 2;
    EXPECT_EQ(f.header["type"], "history");
    EXPECT_EQ(f.header["epoch"], 3);
    EXPECT_EQ(f.header["part"], p);
    EXPECT_EQ(f.header["parts"], parts.size());
    ASSERT_EQ(f.header["runs"].size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(f.header["runs"][k]["name"], h.runs[k].name);
      EXPECT_EQ(f.header["runs"][k]["points"], h.runs[k].columns.size());
      EXPECT_EQ(f.header["runs"][k]["resolution"], 0.01);
      EXPECT_EQ(f.header["runs"][k]["envelope"], false);
    }
    const std::size_t first_of_run = run == 0 ? 0 : run == 1 ? 4 : 6;
    const std::size_t n = h.runs[run].columns.size(), at = (p - first_of_run) * 256;
    EXPECT_EQ(f.header["points"], std::min<std::size_t>(256, n - std::min(n, at))) << "part " << p;
    const std::string key = std::to_string(run) + ".";
    for (const auto& [name, col] : f.cols) EXPECT_EQ(name.rfind(key, 0), 0u) << name << ": a part holds one run";
    t[run].insert(t[run].end(), f.cols.at(key + "t").begin(), f.cols.at(key + "t").end());
    e[run].insert(e[run].end(), f.cols.at(key + "e").begin(), f.cols.at(key + "e").end());
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const runtime::HistoryColumns& c = h.runs[k].columns;
    ASSERT_EQ(t[k].size(), c.size()) << k;
    for (std::size_t i = 0; i < c.size(); ++i) {
      EXPECT_EQ(t[k][i], c.c[LightSample::t][i]);
      EXPECT_EQ(e[k][i], static_cast<double>(static_cast<float>(c.c[LightSample::e][i])));
    }
  }
}

}  // namespace
}  // namespace hstsim::codec
