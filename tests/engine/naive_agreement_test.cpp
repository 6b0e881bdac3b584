// The engine against an independent naive transcription of engine/MODEL.md (tests/bench): the same
// trajectory up to rounding, on the failure cases where most of the machinery is at work.

#include <gtest/gtest.h>

#include <cmath>

#include "naive_reference.hpp"
#include "paper_cases.hpp"
#include "test_support.hpp"

namespace hstsim {
namespace {

class NaiveAgreement : public ::testing::TestWithParam<int> {};

TEST_P(NaiveAgreement, SameErrorEverySecond) {
  Scenario sc = fixtures::paper_case(GetParam());
  sc.duration = 1300;
  const bench::NaiveResult naive = bench::naive_run(sc);
  std::vector<double> engine;
  Simulation sim(sc);
  engine.push_back(sim.point().e);
  while (!sim.done()) {
    sim.step();
    if (std::abs(sim.time() - std::round(sim.time())) < 1e-9) engine.push_back(sim.point().e);
  }
  ASSERT_EQ(engine.size(), naive.e_at_seconds.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < engine.size(); ++i) worst = std::max(worst, std::abs(engine[i] - naive.e_at_seconds[i]));
  RecordProperty("worst_difference_m", std::to_string(worst));
  EXPECT_LT(worst, 1e-7) << "largest |e_engine - e_naive| over the run";
  EXPECT_EQ(sim.steps(), naive.steps);
}

INSTANTIATE_TEST_SUITE_P(Cases, NaiveAgreement, ::testing::Values(1, 2, 3, 4, 5));

}  // namespace
}  // namespace hstsim
