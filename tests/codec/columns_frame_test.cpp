// The compact /ws encoding against its documented layout (tests/lib/columns_read.hpp reads it
// from the description, not from the writer): what is float64 and float32, the alignment that
// lets a browser read the columns in place, the values (exact for float64, the float32 rounding of
// each double otherwise, NaN kept), and a history cut into parts that join to the whole.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "server/codec/api_codec.hpp"
#include "server/codec/columns_frame.hpp"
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
  const std::string frame = columns_frame({{"type", "history"}, {"seq", 5}}, h, 0, h.size());
  const auto f = read_frame(frame);
  EXPECT_EQ(f.header["type"], "history");
  EXPECT_EQ(f.header["seq"], 5);
  EXPECT_EQ(f.header["points"], 37);
  ASSERT_EQ(f.cols.size(), static_cast<std::size_t>(LightSample::channels(2)));
  for (int k = 0; k < LightSample::channels(2); ++k) {
    const std::string name = LightSample::name(k);
    const bool f64 = name == "t" || name == "x" || name == "xm";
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
  runtime::StreamBatch b;
  b.seq = 42;
  b.skipped = 3;
  b.xi = 1;
  for (int i = 0; i < 5; ++i) {
    LightSample s;
    for (int k = 0; k < LightSample::kChannels; ++k) s.c[k] = 0.1 * i + 1.0 / (k + 3);
    b.samples.push_back(s);
  }
  runtime::Snapshot snap;
  const std::string bin = batch_to_binary(b, snap, 1765800000123.5);
  const nlohmann::json js = nlohmann::json::parse(batch_to_json(b, snap, 1765800000123.5));
  const auto f = read_frame(bin);
  // The header's first bytes are what a load generator scans for: type first, then seq and wall.
  EXPECT_EQ(bin.compare(8, 24, "{\"type\":\"samples\",\"seq\":"), 0) << bin.substr(8, 40);
  for (const char* k : {"type", "seq", "skipped", "wall", "state"}) EXPECT_EQ(f.header[k], js[k]) << k;
  for (const auto& [name, col] : f.cols) {
    ASSERT_TRUE(js.contains(name)) << name;
    ASSERT_EQ(col.size(), js[name].size()) << name;
    for (std::size_t i = 0; i < col.size(); ++i)  // JSON has 7 significant digits, float32 about 7.2
      EXPECT_NEAR(col[i], js[name][i].get<double>(), 1e-6 * std::abs(col[i])) << name << "[" << i << "]";
  }
}

TEST(ColumnsFrame, AHistoryInPartsJoinsToTheWholeAndAnEmptyOneIsOnePart) {
  const runtime::HistoryColumns h = history(1000, 2);
  const auto parts = history_parts(h, 256);
  ASSERT_EQ(parts.size(), 4u);
  std::vector<double> t, e;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const auto f = read_frame(*parts[p]);
    EXPECT_EQ(f.header["type"], "history");
    EXPECT_EQ(f.header["part"], p);
    EXPECT_EQ(f.header["parts"], 4);
    EXPECT_EQ(f.header["points"], p < 3 ? 256 : 1000 - 3 * 256);
    EXPECT_EQ(f.header["resolution"], 0.01);
    EXPECT_EQ(f.header["envelope"], false);
    t.insert(t.end(), f.cols.at("t").begin(), f.cols.at("t").end());
    e.insert(e.end(), f.cols.at("e").begin(), f.cols.at("e").end());
  }
  ASSERT_EQ(t.size(), 1000u);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i], h.c[LightSample::t][i]);
    EXPECT_EQ(e[i], static_cast<double>(static_cast<float>(h.c[LightSample::e][i])));
  }

  const auto none = history_parts(runtime::HistoryColumns{}, 256);
  ASSERT_EQ(none.size(), 1u);
  const auto f = read_frame(*none[0]);
  EXPECT_EQ(f.header["points"], 0);
  EXPECT_EQ(f.header["parts"], 1);
  EXPECT_EQ(f.cols.at("t").size(), 0u);
}

}  // namespace
}  // namespace hstsim::codec
