// The bounded history: raw recent samples, an overview that keeps every peak, memory that does
// not grow with the run's length.

#include "engine/runtime/history_store.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace hstsim::runtime {
namespace {

LightSample at(double t, double e) {
  LightSample s;
  s.c.fill(0.0);
  s.c[LightSample::t] = t;
  s.c[LightSample::e] = e;
  return s;
}

TEST(HistoryStore, RecentSamplesComeBackRaw) {
  HistoryStore h({1000, 64, 0.01});
  for (int i = 0; i <= 500; ++i) h.append(at(i * 0.01, std::sin(i * 0.01)));
  const HistoryColumns c = h.query(1.0, 2.0, 100000);
  EXPECT_FALSE(c.envelope);
  ASSERT_EQ(c.size(), 101u);
  EXPECT_DOUBLE_EQ(c.c[LightSample::t].front(), 1.0);
  EXPECT_DOUBLE_EQ(c.c[LightSample::e][10], std::sin(110 * 0.01));
}

TEST(HistoryStore, DecimationKeepsASingleSampleSpike) {
  HistoryStore h({100000, 64, 0.01});
  for (int i = 0; i < 50000; ++i) h.append(at(i * 0.01, i == 31234 ? 5.0 : 0.0));
  const HistoryColumns c = h.query(0, 1e9, 200);
  EXPECT_TRUE(c.envelope);
  EXPECT_LE(c.size(), 200u);
  EXPECT_EQ(*std::max_element(c.c[LightSample::e].begin(), c.c[LightSample::e].end()), 5.0);
}

TEST(HistoryStore, MemoryIsBoundedAndTheOverviewKeepsPeaks) {
  HistoryStore h({6000, 512, 0.01});
  const std::size_t before = h.memory_bytes();
  // Ten simulated hours at 100 Hz.
  for (long i = 0; i < 3600L * 100 * 10; ++i) h.append(at(i * 0.01, i == 1234567 ? -7.0 : 0.0));
  EXPECT_EQ(h.memory_bytes(), before);
  EXPECT_EQ(h.size(), 6000u);
  EXPECT_DOUBLE_EQ(h.first_time(), 0.0);
  const HistoryColumns all = h.query(0, 1e9, 10000);
  EXPECT_TRUE(all.envelope);
  EXPECT_LE(all.size(), 1024u);
  EXPECT_EQ(*std::min_element(all.c[LightSample::e].begin(), all.c[LightSample::e].end()), -7.0);
  EXPECT_NEAR(all.c[LightSample::t].front(), 0.0, 1e-12);
  EXPECT_NEAR(all.c[LightSample::t].back(), 36000.0 - 0.01, 1e-6);
}

TEST(HistoryStore, ReplacingTheNewestSampleKeepsBothValuesInTheOverview) {
  // Raw window of 10 samples, so that the older part of a query is the overview's envelope.
  HistoryStore h({10, 64, 0.01});
  for (int i = 0; i < 30; ++i) h.append(at(i * 0.01, i == 29 ? -2.0 : 1.0));
  h.replace_last(at(0.29, 3.0));
  const HistoryColumns raw = h.query(0.25, 0.29, 1000);
  EXPECT_FALSE(raw.envelope);
  ASSERT_EQ(raw.size(), 5u);
  EXPECT_EQ(raw.c[LightSample::e].back(), 3.0);
  EXPECT_EQ(raw.c[LightSample::e][3], 1.0);
  EXPECT_EQ(h.size(), 10u);
  for (int i = 30; i < 60; ++i) h.append(at(i * 0.01, 1.0));  // 0.29 leaves the raw window
  const HistoryColumns env = h.query(0.0, 0.59, 1000);
  EXPECT_TRUE(env.envelope);
  EXPECT_EQ(*std::max_element(env.c[LightSample::e].begin(), env.c[LightSample::e].end()), 3.0);
  EXPECT_EQ(*std::min_element(env.c[LightSample::e].begin(), env.c[LightSample::e].end()), -2.0);
}

TEST(HistoryStore, ClearStartsOver) {
  HistoryStore h({10, 4, 0.01});
  for (int i = 0; i < 100; ++i) h.append(at(i, 1));
  h.clear();
  EXPECT_EQ(h.size(), 0u);
  EXPECT_TRUE(std::isnan(h.first_time()));
  EXPECT_EQ(h.query(0, 100, 10).size(), 0u);
}

}  // namespace
}  // namespace hstsim::runtime
