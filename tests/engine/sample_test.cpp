// The two ways of reading a run's point agree: LightSample (what the trace file and the live
// history keep, read in place without copying the estimates) holds, bit for bit, the values of the
// full Sample, under every controller, through the modes, failures and disturbance pieces.

#include <gtest/gtest.h>

#include <cstring>

#include "engine/core/lyapunov_monitor.hpp"
#include "paper_cases.hpp"

namespace hstsim {
namespace {

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Case {
  int paper_case;
  ControllerKind kind;
};

class LightSampleAgrees : public ::testing::TestWithParam<Case> {};

TEST_P(LightSampleAgrees, WithTheFullSampleBitForBit) {
  Scenario sc = fixtures::paper_case(GetParam().paper_case);
  sc.controller.kind = GetParam().kind;
  sc.duration = 1250;  // every mode, the three failure pieces, the disturbance pieces
  sc.output_every = 1.0;
  Simulation sim(sc);
  LyapunovMonitor monitor(sim);
  LightSample light;
  int checked = 0;
  auto check = [&] {
    Sample s = sim.sample();
    monitor.annotate(s);
    sim.light_sample(light);
    EXPECT_TRUE(std::isnan(light.c[LightSample::v2])) << "V2 is the monitor's to fill";
    monitor.annotate(light);
    using L = LightSample;
    const auto& c = light.c;
    const double expected[][2] = {
        {c[L::t], s.p.t},          {c[L::x], s.p.x},
        {c[L::v], s.p.v},          {c[L::xm], s.p.xm},
        {c[L::vm], s.p.vm},        {c[L::e], s.p.e},
        {c[L::ev], s.p.ev},        {c[L::F], s.p.F},
        {c[L::nu0], s.p.nu0},      {c[L::z2], s.p.z2},
        {c[L::am], s.am},          {c[L::mode], s.mode + 1.0},
        {c[L::healthy], s.healthy_true},
        {c[L::healthy_est], s.healthy_est},
        {c[L::rho_h], sc.controller.kind == ControllerKind::pid ? kNaN : s.est.rho},
        {c[L::rho_true], s.rho_true},
        {c[L::lambda], s.lambda},  {c[L::v2], s.v2},
        {c[L::dbar], s.dbar},
    };
    for (const auto& [got, want] : expected) ASSERT_TRUE(same(got, want)) << "t = " << s.p.t << ": " << got << " vs " << want;
    for (int k = 0; k < L::kMaxXi; ++k)
      ASSERT_TRUE(same(c[L::xi0 + k], k < static_cast<int>(s.xi.size()) ? s.xi[k] : kNaN)) << "xi" << k;
    ++checked;
  };
  check();
  while (!sim.done()) {
    sim.step();
    if (sim.at_output()) check();
  }
  EXPECT_EQ(checked, 1251);
}

INSTANTIATE_TEST_SUITE_P(Presets, LightSampleAgrees,
                         ::testing::Values(Case{2, ControllerKind::adaptive}, Case{2, ControllerKind::fixed_gain},
                                           Case{2, ControllerKind::pid}, Case{3, ControllerKind::adaptive},
                                           Case{4, ControllerKind::adaptive}, Case{4, ControllerKind::pid},
                                           Case{5, ControllerKind::adaptive}));

}  // namespace
}  // namespace hstsim
