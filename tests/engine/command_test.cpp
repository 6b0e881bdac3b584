// Live commands: every refusal names its field and says what kind it is (a bad value, something
// that does not exist, or a conflict with the run's state), and changes nothing.

#include <gtest/gtest.h>

#include <cstring>

#include "engine/core/simulation.hpp"
#include "paper_cases.hpp"

namespace hstsim {
namespace {

/// A short case-2 run (one motor failed from 600 s) stepped to t = 10 s.
class Refusal : public ::testing::Test {
 protected:
  Refusal() : sim_(scenario()) {
    while (sim_.time() < 10.0 - 1e-9) sim_.step();
  }
  static Scenario scenario() {
    Scenario sc = fixtures::paper_case(2);
    sc.duration = 20;
    return sc;
  }
  /// Applies `c`, expects a refusal of `kind` naming `path`, and checks that nothing changed.
  void expect_refused(const Command& c, ErrorKind kind, const std::string& path) {
    const StepPoint before = sim_.point();
    const std::size_t faults = sim_.faults().size();
    const ControllerSpec controller = sim_.controller();
    const std::optional<Error> err = sim_.apply(c);
    ASSERT_TRUE(err.has_value());
    EXPECT_EQ(err->kind, kind) << err->message;
    EXPECT_EQ(err->path, path) << err->message;
    EXPECT_FALSE(err->message.empty());
    EXPECT_EQ(std::memcmp(&before, &sim_.point(), sizeof before), 0);
    EXPECT_EQ(sim_.faults().size(), faults);
    EXPECT_EQ(sim_.controller(), controller);
  }
  static InjectFault stuck(int motor, double from) {
    FaultSpec f;
    f.motor = motor;
    f.from = from;
    f.force = constant_signal(1e5);
    return InjectFault{f};
  }
  Simulation sim_;
};

TEST_F(Refusal, BadValuesAreInvalid) {
  expect_refused(stuck(17, 10.0), ErrorKind::invalid, "motor");
  InjectFault loe = stuck(3, 10.0);
  loe.fault.kind = FaultSpec::Kind::effectiveness;
  loe.fault.effectiveness = 1.5;
  expect_refused(loe, ErrorKind::invalid, "effectiveness");
  InjectFault empty = stuck(3, 12.0);
  empty.fault.to = 11.0;
  expect_refused(empty, ErrorKind::invalid, "until");
  GainUpdate g;
  g.r2 = -1.0;
  expect_refused(g, ErrorKind::invalid, "r2");
  GainUpdate sw;
  sw.switching = "smooth";
  expect_refused(sw, ErrorKind::invalid, "switching");
}

TEST_F(Refusal, AnUnknownSwitchingKindNamesTheKindsOfTheTable) {
  GainUpdate sw;
  sw.switching = "smooth";
  const std::optional<Error> err = sim_.apply(Command{sw});
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->message, "must be \"sign\" or \"sat\"");
}

TEST_F(Refusal, AnUnknownFaultIdIsNotFound) { expect_refused(RepairFault{42}, ErrorKind::not_found, "id"); }

TEST_F(Refusal, WhatTheRunsStateForbidsIsAConflict) {
  // A start in the past.
  expect_refused(stuck(3, 5.0), ErrorKind::conflict, "at");
  // Motor 1 fails from 600 s in this scenario: a second fault on it that would overlap.
  expect_refused(stuck(1, 700.0), ErrorKind::conflict, "motor");
  // An id already given out (the scenario's faults are 1..3).
  InjectFault taken = stuck(4, 10.0);
  taken.fault.id = 2;
  expect_refused(taken, ErrorKind::conflict, "id");
  // A fault that has already ended: inject one, repair it, repair it again.
  ASSERT_FALSE(sim_.apply(stuck(5, 10.0)));
  const int id = sim_.faults().back().id;
  ASSERT_FALSE(sim_.apply(RepairFault{id}));
  expect_refused(RepairFault{id}, ErrorKind::conflict, "id");
}

TEST(RunEnded, EveryCommandIsAConflict) {
  Scenario sc = fixtures::paper_case(1);
  sc.duration = 0.01;
  Simulation finished(sc);
  while (!finished.done()) finished.step();
  ASSERT_EQ(finished.status().state, RunState::finished);
  GainUpdate g;
  g.r1 = 2.0;
  for (const Command& c : {Command{g}, Command{RepairFault{1}}}) {
    const std::optional<Error> err = finished.apply(c);
    ASSERT_TRUE(err.has_value());
    EXPECT_EQ(err->kind, ErrorKind::conflict);
    EXPECT_NE(err->message.find("finished"), std::string::npos) << err->message;
  }

  sc.limits.max_abs_e = 0.1;  // the initial error is 0.55 m: diverged at once
  Simulation diverged(sc);
  ASSERT_EQ(diverged.status().state, RunState::diverged);
  const std::optional<Error> err = diverged.apply(g);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->kind, ErrorKind::conflict);
  EXPECT_NE(err->message.find("diverged"), std::string::npos) << err->message;
}

}  // namespace
}  // namespace hstsim

namespace hstsim {
namespace {

// The model is immutable: commands change the run's data (faults(), controller(), bounds()),
// never the scenario the run was given.
TEST(ModelAndData, CommandsChangeTheRunsDataNotItsScenario) {
  Scenario sc = fixtures::paper_case(3);
  sc.duration = 50;
  Simulation sim(sc);
  EXPECT_EQ(sim.scenario(), sc);
  ASSERT_EQ(sim.faults().size(), 3u);
  EXPECT_EQ(sim.faults()[0].id, 1);  // ids given by the run
  EXPECT_EQ(sc.faults[0].id, 0);
  EXPECT_EQ(*sim.controller().gains.rho, *sc.controller.gains.rho);

  while (sim.time() < 5.0 - 1e-9) sim.step();
  FaultSpec loe;
  loe.motor = 4;
  loe.from = 5.0;
  loe.kind = FaultSpec::Kind::effectiveness;
  loe.effectiveness = 0.5;
  loe.unparam = Signal{{SignalTerm::sine(700, 0.1)}};
  ASSERT_FALSE(sim.apply(InjectFault{loe}));
  ASSERT_FALSE(sim.apply(RepairFault{2}));
  GainUpdate g;
  g.r2 = 3.0;
  g.gamma_rho = 1e4;
  ASSERT_FALSE(sim.apply(g));
  while (!sim.done()) sim.step();

  EXPECT_EQ(sim.scenario(), sc) << "the scenario is the model: never changed by the run";
  ASSERT_EQ(sim.faults().size(), 4u);
  EXPECT_EQ(sim.faults()[3].id, 4);
  EXPECT_EQ(sim.faults()[3].unparam_bound, 700.0) << "resolved in the run's data";
  EXPECT_EQ(sim.faults()[1].to, sim.faults()[1].from) << "fault 2 was pending: cancelled";
  EXPECT_EQ(sim.controller().r2, 3.0);
  EXPECT_EQ(*sim.controller().gains.rho, 1e4);
  EXPECT_EQ(sc.controller.r2, 2.0);
}

// A scenario that leaves the train-scaled gains unset runs with the resolved ones, and a run
// reports them (the REST gains come from controller()).
TEST(ModelAndData, TheRunsControllerHasEveryGainResolved) {
  Scenario sc;
  sc.duration = 1;
  sc.train.mass = 3e5;
  ASSERT_FALSE(sc.controller.gains.rho.has_value());
  Simulation sim(sc);
  ASSERT_TRUE(sim.controller().gains.rho && sim.controller().gains.xi && sim.controller().gains.rho_knu);
  EXPECT_EQ(sim.controller(), effective_controller(sc));
  EXPECT_DOUBLE_EQ(*sim.controller().gains.rho, 0.1 * 3e5 / (0.35 * 0.35));
}

}  // namespace
}  // namespace hstsim
