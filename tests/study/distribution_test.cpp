// The distributions: their syntax, their refused ranges (each message naming the problem), and
// that each transform is the one distribution.hpp documents, on the documented words.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "server/codec/json_reader.hpp"
#include "server/study/distribution.hpp"

namespace hstsim::study {
namespace {

using nlohmann::json;

std::string refusal(const std::string& text) {
  try {
    parse_distribution(text, "--vary x");
  } catch (const Refusal& e) {
    EXPECT_EQ(e.path(), "--vary x");
    return e.what();
  }
  return "accepted";
}

TEST(Distribution, ParsesEveryKindWithBlanksAndExponents) {
  EXPECT_EQ(parse_distribution("uniform(100, 900)", "p").kind, DistKind::uniform);
  const Distribution l = parse_distribution(" loguniform( 1e-3 ,1E2 ) ", "p");
  EXPECT_EQ(l.kind, DistKind::loguniform);
  EXPECT_EQ(l.a, 1e-3);
  EXPECT_EQ(l.b, 100.0);
  EXPECT_EQ(parse_distribution("normal(0.9,0.05)", "p").b, 0.05);
  const Distribution i = parse_distribution("int(1,16)", "p");
  EXPECT_TRUE(i.integral());
  const Distribution c = parse_distribution("choice(sign, \"sat\")", "p");
  EXPECT_TRUE(c.strings());
  EXPECT_EQ(c.choices, (std::vector<json>{"sign", "sat"}));
  EXPECT_TRUE(parse_distribution("choice(true,false)", "p").booleans());
  const Distribution n = parse_distribution("choice(1, 2.5, -3)", "p");
  EXPECT_TRUE(n.numeric());
  EXPECT_FALSE(n.integral());
  EXPECT_TRUE(parse_distribution("choice(1,2,3)", "p").integral());
  const Distribution g = parse_distribution("grid(0,1,11)", "p");
  EXPECT_TRUE(g.is_grid());
  EXPECT_EQ(g.points, 11u);
}

TEST(Distribution, MalformedOrImpossibleIsRefusedNamingWhy) {
  EXPECT_NE(refusal("uniform").find("is not a distribution"), std::string::npos);
  EXPECT_NE(refusal("uniform(1)").find("takes 2 arguments"), std::string::npos);
  EXPECT_NE(refusal("uniform(5, 1)").find("a must be less than b"), std::string::npos);
  EXPECT_NE(refusal("uniform(1, 1)").find("a must be less than b"), std::string::npos);
  EXPECT_NE(refusal("uniform(1, x)").find("b = \"x\" is not a finite number"), std::string::npos);
  EXPECT_NE(refusal("uniform(0, inf)").find("not a finite number"), std::string::npos);
  EXPECT_NE(refusal("loguniform(0, 1)").find("must be positive"), std::string::npos);
  EXPECT_NE(refusal("normal(1, 0)").find("sigma must be positive"), std::string::npos);
  EXPECT_NE(refusal("normal(1, -2)").find("sigma must be positive"), std::string::npos);
  EXPECT_NE(refusal("int(1.5, 3)").find("is not an integer"), std::string::npos);
  EXPECT_NE(refusal("int(4, 3)").find("a must not exceed b"), std::string::npos);
  EXPECT_NE(refusal("choice()").find("at least one value"), std::string::npos);
  EXPECT_NE(refusal("choice(1, sat)").find("mix numbers, words and booleans"), std::string::npos);
  EXPECT_NE(refusal("choice(\"a)").find("not closed"), std::string::npos);
  EXPECT_NE(refusal("choice(a b)").find("is not a number, true, false, a word"), std::string::npos);
  EXPECT_NE(refusal("grid(0, 1, 0)").find("n must be 1 .."), std::string::npos);
  EXPECT_NE(refusal("grid(0, 1, 2.5)").find("is not an integer"), std::string::npos);
  EXPECT_NE(refusal("grid(0, 1, 1)").find("one point needs a == b"), std::string::npos);
  EXPECT_NE(refusal("grid(1, 0, 3)").find("a must be less than b"), std::string::npos);
  EXPECT_NE(refusal("gauss(0, 1)").find("unknown distribution \"gauss\""), std::string::npos);
  EXPECT_EQ(refusal("grid(2, 2, 1)"), "accepted");
}

TEST(Distribution, UniformIsAPlusTheSpanTimesTheUnitValue) {
  const Distribution d = parse_distribution("uniform(100, 900)", "p");
  DrawStream s(3, 4, 5), raw(3, 4, 5);
  for (int i = 0; i < 100; ++i) {
    const double u = raw.next_unit();
    const json v = d.draw(s);
    ASSERT_TRUE(v.is_number_float());
    EXPECT_EQ(v.get<double>(), 100.0 + 800.0 * u);
  }
}

TEST(Distribution, IntIsTheLowEndPlusAnUnbiasedIndexBothEndsIncluded) {
  const Distribution d = parse_distribution("int(-2, 2)", "p");
  DrawStream s(3, 0, 0), raw(3, 0, 0);
  int seen_lo = 0, seen_hi = 0;
  for (int i = 0; i < 2000; ++i) {
    const json v = d.draw(s);
    ASSERT_TRUE(v.is_number_integer());
    EXPECT_EQ(v.get<std::int64_t>(), -2 + static_cast<std::int64_t>(raw.next_below(5)));
    seen_lo += v == -2;
    seen_hi += v == 2;
  }
  EXPECT_GT(seen_lo, 300);
  EXPECT_GT(seen_hi, 300);
}

TEST(Distribution, ChoiceTakesTheValueAtAnUnbiasedIndex) {
  const Distribution d = parse_distribution("choice(sign, sat, sign)", "p");
  DrawStream s(8, 1, 2), raw(8, 1, 2);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(d.draw(s), d.choices[raw.next_below(3)]);
}

TEST(Distribution, LogUniformIsUniformInTheLogarithm) {
  const Distribution d = parse_distribution("loguniform(1e-3, 1e3)", "p");
  DrawStream s(2, 0, 0), raw(2, 0, 0);
  int below_one = 0;
  for (int i = 0; i < 20000; ++i) {
    const double v = d.draw(s).get<double>();
    const double u = raw.next_unit();
    ASSERT_GE(v, 1e-3);
    ASSERT_LE(v, 1e3);
    EXPECT_EQ(v, std::exp(std::log(1e-3) + (std::log(1e3) - std::log(1e-3)) * u));
    below_one += v < 1.0;
  }
  EXPECT_NEAR(below_one, 10000, 400);  // half the decades lie below 1
}

TEST(Distribution, NormalIsBoxMullerOnTwoWordsWithTheRightMoments) {
  const Distribution d = parse_distribution("normal(0.9, 0.05)", "p");
  DrawStream s(4, 0, 0), raw(4, 0, 0);
  double sum = 0, sum2 = 0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const double v = d.draw(s).get<double>();
    const double u1 = raw.next_open_unit(), u2 = raw.next_unit();
    EXPECT_EQ(v, 0.9 + 0.05 * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.9, 4 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 0.05 * 0.02);
}

TEST(Distribution, GridPointsAreExactAtBothEndsAndRoundInBetween) {
  const Distribution g = parse_distribution("grid(0, 1, 11)", "p");
  EXPECT_EQ(g.grid_point(0).get<double>(), 0.0);
  EXPECT_EQ(g.grid_point(3).get<double>(), 0.3);  // (0 * 7 + 1 * 3) / 10, not 3 * 0.1
  EXPECT_EQ(g.grid_point(10).get<double>(), 1.0);
  const Distribution m = parse_distribution("grid(1, 16, 16)", "p");
  EXPECT_TRUE(m.integral());
  for (std::uint64_t k = 0; k < 16; ++k) EXPECT_EQ(m.grid_point(k), json(static_cast<std::int64_t>(k + 1)));
  const Distribution odd = parse_distribution("grid(0.1, 0.7, 3)", "p");
  EXPECT_EQ(odd.grid_point(2).get<double>(), 0.7);
  EXPECT_FALSE(odd.integral());
}

}  // namespace
}  // namespace hstsim::study
