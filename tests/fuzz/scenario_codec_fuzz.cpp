// libFuzzer target: the scenario file format. Any bytes must give a Scenario that validates, or a
// Refusal naming a field; never a crash, a hang or an exception of another kind. Accepted
// scenarios also round-trip through JSON, and the engine takes a few hundred steps of them
// (valid input must never make it misbehave: NaN or runaway is a reported state, not UB).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/core/simulation.hpp"
#include "server/codec/scenario_codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hstsim::Scenario sc = hstsim::codec::scenario_from_text(text);
    if (!hstsim::validate(sc).empty()) std::abort();
    if (!(hstsim::codec::scenario_from_json(hstsim::codec::scenario_to_json(sc)) == sc)) std::abort();
    if (sc.train.motors <= 64) {
      hstsim::Simulation sim(sc);
      for (int i = 0; i < 300 && !sim.done(); ++i) sim.step();
      sim.sample();
    }
  } catch (const hstsim::Refusal&) {
  }
  return 0;
}
