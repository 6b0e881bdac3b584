// A comparison hands a gain update's plugin parameters to every run's law before any run changes
// (Simulation::offer_plugin_params), so that one law's refusal leaves all as they were. The offer
// is a value the caller holds until it applies or withdraws it: offers to several runs stand side
// by side, and a run keeps no note of one. The law is tests/plugins/tunable.c, whose command is
// its "force" parameter.

#include <gtest/gtest.h>

#include <variant>

#include "engine/core/simulation.hpp"
#include "engine/plugin/plugin_library.hpp"
#include "paper_cases.hpp"

namespace hstsim {
namespace {

const char* const kForce = "plugin.tunable.force";

Scenario tunable_case(std::optional<double> force = std::nullopt) {
  Scenario sc = fixtures::paper_case(1);
  sc.duration = 1.0;
  sc.controller.kind = ControllerKind::plugin;
  sc.controller.plugin.library = TUNABLE_PLUGIN;
  sc.controller.plugin.law = load_plugin_library(TUNABLE_PLUGIN);
  if (force) sc.controller.plugin.params["force"] = *force;
  return sc;
}

GainUpdate force_update(double force) {
  GainUpdate g;
  g.plugin[kForce] = force;
  return g;
}

/// The law's command after three more steps of `sim`.
double command_after_steps(Simulation& sim) {
  for (int i = 0; i < 3; ++i) sim.step();
  return sim.point().nu0;
}

TEST(PluginParamsOffer, OffersToTwoRunsStandApartUntilOneIsAppliedAndTheOtherWithdrawn) {
  Simulation at_10(tunable_case()), at_20(tunable_case(20.0));
  const double nu0_10 = command_after_steps(at_10), nu0_20 = command_after_steps(at_20);
  ASSERT_NE(nu0_10, nu0_20) << "the law's command shows its force";

  Simulation a(tunable_case()), b(tunable_case());
  auto offer_a = a.offer_plugin_params(force_update(20.0));
  auto offer_b = b.offer_plugin_params(force_update(30.0));
  ASSERT_TRUE(std::holds_alternative<PluginParamsOffer>(offer_a));
  ASSERT_TRUE(std::holds_alternative<PluginParamsOffer>(offer_b));
  EXPECT_TRUE(a.controller().plugin.params.empty()) << "an offer changes the run's settings only once applied";

  b.withdraw_plugin_params(std::get<PluginParamsOffer>(offer_b));
  EXPECT_FALSE(a.apply(std::get<PluginParamsOffer>(offer_a)).has_value());
  EXPECT_EQ(a.controller().plugin.params.at("force"), 20.0);
  EXPECT_EQ(command_after_steps(a), nu0_20) << "the applied offer's force is the law's";
  EXPECT_TRUE(b.controller().plugin.params.empty());
  EXPECT_EQ(command_after_steps(b), nu0_10) << "the withdrawn offer's law has its force back";
}

// A refusal by the law is no offer: it names the parameter, and the run is as it was.
TEST(PluginParamsOffer, ALawsRefusalIsAnErrorAndLeavesTheRunAsItWas) {
  Simulation ref(tunable_case()), sim(tunable_case());
  const auto refused = sim.offer_plugin_params(force_update(666.0));
  ASSERT_TRUE(std::holds_alternative<Error>(refused));
  EXPECT_EQ(std::get<Error>(refused).path, kForce);
  EXPECT_TRUE(sim.controller().plugin.params.empty());
  EXPECT_EQ(command_after_steps(sim), command_after_steps(ref));
}

}  // namespace
}  // namespace hstsim
