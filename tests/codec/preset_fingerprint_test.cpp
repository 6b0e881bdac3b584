// The shipped presets, run to the end, hash to the values recorded when this test was written:
// every step's outputs and, at every output time, the whole sample (estimates, V2, per-motor
// forces) enter a 64-bit FNV-1a hash of their bit patterns. Any refactor that changes a single
// bit of a preset's trajectory, under any of the three controllers, fails here.
//
// After an intended change of the numbers (never a refactor), print the new values with
// HSTSIM_PRINT_FINGERPRINTS=1 and update the table, saying why in the commit.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

#include "engine/core/lyapunov_monitor.hpp"
#include "engine/core/simulation.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_request.hpp"

namespace hstsim {
namespace {

class Fnv1a {
 public:
  void add(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int i = 0; i < 8; ++i) {
      h_ ^= (bits >> (8 * i)) & 0xffu;
      h_ *= 0x100000001b3ull;
    }
  }
  void add(const std::vector<double>& v) {
    add(static_cast<double>(v.size()));
    for (double x : v) add(x);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

void add_point(Fnv1a& h, const StepPoint& p) {
  for (double v : {p.t, p.x, p.v, p.xm, p.vm, p.e, p.ev, p.z2, p.F, p.nu0}) h.add(v);
}

void add_sample(Fnv1a& h, const Sample& s) {
  add_point(h, s.p);
  for (double v : {s.am, double(s.mode), s.healthy_true, s.healthy_est, s.est.a, s.est.b, s.est.c,
                   s.est.vartheta, s.est.D, s.est.rho, s.rho_true, s.lambda, s.v2, s.dbar})
    h.add(v);
  h.add(s.xi);
  h.add(s.xi_true);
  h.add(s.motor_force);
}

std::uint64_t fingerprint(const std::string& preset, ControllerKind kind) {
  Scenario sc = codec::load_scenario(preset);
  sc.controller.kind = kind;
  Simulation sim(sc);
  LyapunovMonitor monitor(sim);  // V2 and the true xi are the monitor's
  auto sample = [&] {
    Sample s = sim.sample();
    monitor.annotate(s);
    return s;
  };
  Fnv1a h;
  add_sample(h, sample());
  while (!sim.done()) {
    sim.step();
    add_point(h, sim.point());
    if (sim.at_output()) add_sample(h, sample());
  }
  h.add(double(sim.steps()));
  h.add(double(static_cast<int>(sim.status().state)));
  return h.value();
}

const char* kind_name(ControllerKind k) {
  switch (k) {
    case ControllerKind::adaptive: return "adaptive";
    case ControllerKind::fixed_gain: return "fixed_gain";
    case ControllerKind::pid: return "pid";
    case ControllerKind::plugin: return "plugin";  // not fingerprinted: no library here
  }
  return "?";
}

struct Case {
  const char* preset;
  ControllerKind kind;
  std::uint64_t expected;
};

// Recorded on commit 4b897d7 (before the engine's model/data split).
const Case kCases[] = {
  {"paper-case1", ControllerKind::adaptive, 0xb677b499901af8d2ull},
  {"paper-case1", ControllerKind::fixed_gain, 0xad89920194a44464ull},
  {"paper-case1", ControllerKind::pid, 0x2342f38eed03c924ull},
  {"paper-case2", ControllerKind::adaptive, 0x9dad3dd540cf6c69ull},
  {"paper-case2", ControllerKind::fixed_gain, 0x9ef17daf9f2de4fbull},
  {"paper-case2", ControllerKind::pid, 0xc142feedc8929035ull},
  {"paper-case3", ControllerKind::adaptive, 0x533b4ca66f4be7dfull},
  {"paper-case3", ControllerKind::fixed_gain, 0xb0efc3e22d23755dull},
  {"paper-case3", ControllerKind::pid, 0xd0db3147a045120bull},
  {"paper-case4", ControllerKind::adaptive, 0x30beae7e0525eea2ull},
  {"paper-case4", ControllerKind::fixed_gain, 0x41f98186c4ee30f6ull},
  {"paper-case4", ControllerKind::pid, 0xaa10f4a0ac8c9a46ull},
  {"paper-case5", ControllerKind::adaptive, 0x4250b308f385c09cull},
  {"paper-case5", ControllerKind::fixed_gain, 0xf15a8b3943939cd3ull},
  {"paper-case5", ControllerKind::pid, 0x1ebf3efeedfea26aull},
  {"paper-case5-scaled", ControllerKind::adaptive, 0xcd5af73dd2b5ed49ull},
  {"paper-case5-scaled", ControllerKind::fixed_gain, 0x01100cf064cff8beull},
  {"paper-case5-scaled", ControllerKind::pid, 0x3ad3039e5b43dbadull},
};

class PresetFingerprint : public ::testing::TestWithParam<Case> {};

TEST_P(PresetFingerprint, TrajectoryIsBitIdenticalToTheRecordedOne) {
  const Case& c = GetParam();
  const std::uint64_t got = fingerprint(c.preset, c.kind);
  if (std::getenv("HSTSIM_PRINT_FINGERPRINTS"))
    std::printf("  {\"%s\", ControllerKind::%s, 0x%016llxull},\n", c.preset, kind_name(c.kind),
                static_cast<unsigned long long>(got));
  EXPECT_EQ(got, c.expected) << c.preset << " with " << kind_name(c.kind) << ": got 0x" << std::hex << got;
}

TEST(PresetFingerprint, EveryPresetAndControllerIsCovered) {
  std::map<std::string, int> seen;
  for (const Case& c : kCases) ++seen[c.preset];
  for (const std::string& name : codec::preset_names()) EXPECT_EQ(seen[name], 3) << name;
  EXPECT_EQ(seen.size(), codec::preset_names().size());
}

INSTANTIATE_TEST_SUITE_P(Presets, PresetFingerprint, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = std::string(i.param.preset) + "_" + kind_name(i.param.kind);
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace hstsim
