// The generator is Philox4x64-10 as published (known-answer vectors of Random123), and the
// stream layout and the transforms of counter_rng.hpp are what it documents.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>
#include <vector>

#include "server/study/counter_rng.hpp"

namespace hstsim::study {
namespace {

TEST(CounterRng, Philox4x64_10MatchesTheKnownAnswerVectors) {
  // Random123's kat_vectors for philox4x64 with 10 rounds: counter, key -> output.
  EXPECT_EQ(philox4x64_10({0, 0, 0, 0}, {0, 0}),
            (std::array<std::uint64_t, 4>{0x16554d9eca36314cULL, 0xdb20fe9d672d0fdcULL, 0xd7e772cee186176bULL, 0x7e68b68aec7ba23bULL}));
  const std::uint64_t f = ~0ULL;
  EXPECT_EQ(philox4x64_10({f, f, f, f}, {f, f}),
            (std::array<std::uint64_t, 4>{0x87b092c3013fe90bULL, 0x438c3c67be8d0224ULL, 0x9cc7d7c69cd777b6ULL, 0xa09caebf594f0ba0ULL}));
  EXPECT_EQ(philox4x64_10({0x243f6a8885a308d3ULL, 0x13198a2e03707344ULL, 0xa4093822299f31d0ULL, 0x082efa98ec4e6c89ULL},
                          {0x452821e638d01377ULL, 0xbe5466cf34e90c6cULL}),
            (std::array<std::uint64_t, 4>{0xa528f45403e61d95ULL, 0x38c72dbd566e9788ULL, 0xa5a1610e72fd18b5ULL, 0x57bd43b5e52b7fe6ULL}));
}

TEST(CounterRng, AStreamIsTheBlocksOfItsCounterWordByWord) {
  DrawStream s(42, 7, 3);
  for (std::uint64_t block = 0; block < 3; ++block) {
    const auto words = philox4x64_10({7, 3, block, 0}, {42, 0});
    for (std::uint64_t w : words) EXPECT_EQ(s.next_u64(), w);
  }
}

TEST(CounterRng, UnitValuesAreTheTop53BitsScaled) {
  DrawStream s(1, 0, 0), t(1, 0, 0);
  for (int i = 0; i < 8; ++i) {
    const std::uint64_t u = t.next_u64();
    EXPECT_EQ(s.next_unit(), static_cast<double>(u >> 11) / 9007199254740992.0);
  }
  DrawStream o(1, 0, 0), p(1, 0, 0);
  for (int i = 0; i < 8; ++i) {
    const double v = o.next_open_unit();
    EXPECT_EQ(v, static_cast<double>((p.next_u64() >> 11) + 1) / 9007199254740992.0);
    EXPECT_GT(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
}

TEST(CounterRng, StreamsOfOtherSamplesParametersOrSeedsDiffer) {
  std::set<std::uint64_t> first;
  for (std::uint64_t seed : {1, 2})
    for (std::uint64_t stream : {0, 1, 1000})
      for (std::uint64_t parameter : {0, 1}) first.insert(DrawStream(seed, stream, parameter).next_u64());
  EXPECT_EQ(first.size(), 12u);
}

TEST(CounterRng, NextBelowIsUnbiasedAndInRange) {
  // 3 does not divide 2^64: the rejection keeps the three values equally likely. 60,000 draws:
  // each count within 4 standard deviations (sqrt(60000 * 1/3 * 2/3) = 115) of 20,000.
  DrawStream s(5, 0, 0);
  std::array<int, 3> counts{};
  for (int i = 0; i < 60000; ++i) {
    const std::uint64_t v = s.next_below(3);
    ASSERT_LT(v, 3u);
    ++counts[v];
  }
  for (int c : counts) EXPECT_NEAR(c, 20000, 460);
  // Powers of two and 1 take every word as it is.
  DrawStream a(5, 1, 0), b(5, 1, 0);
  EXPECT_EQ(a.next_below(8), b.next_u64() % 8);
  EXPECT_EQ(a.next_below(1), 0u);
}

TEST(CounterRng, NextBelowRejectsTheWordsThatWouldBiasIt) {
  // n = 2^63 + 1: floor(2^64 / n) = 1, so every word >= n is rejected and the next one taken.
  const std::uint64_t n = (1ULL << 63) + 1;
  DrawStream s(9, 0, 0), raw(9, 0, 0);
  for (int i = 0; i < 16; ++i) {
    std::uint64_t expect;
    do expect = raw.next_u64();
    while (expect >= n);
    EXPECT_EQ(s.next_below(n), expect);
  }
}

}  // namespace
}  // namespace hstsim::study
