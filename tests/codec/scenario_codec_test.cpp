// The scenario file format: the presets are Section VIII (engine/MODEL.md, "Presets"), every validation rule names
// its field, a scenario survives writing and reading back unchanged.

#include "server/codec/scenario_codec.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstring>

#include "engine/core/simulation.hpp"

#include "paper_cases.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_request.hpp"

namespace hstsim::codec {
namespace {

using nlohmann::json;

TEST(Presets, AllFiveAndTheScaledVariantShip) {
  const std::vector<std::string> names = preset_names();
  for (const char* n : {"paper-case1", "paper-case2", "paper-case3", "paper-case4", "paper-case5", "paper-case5-scaled"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

class PresetFile : public ::testing::TestWithParam<int> {};

// The JSON presets against their C++ transcription in tests/engine/paper_cases.hpp.
TEST_P(PresetFile, IsTheModelsSectionVIIIScenario) {
  const int k = GetParam();
  Scenario file = load_scenario("paper-case" + std::to_string(k));
  Scenario model = fixtures::paper_case(k);
  file.description.clear();
  EXPECT_EQ(file.name, model.name);
  EXPECT_EQ(file.train, model.train);
  EXPECT_EQ(file.reference, model.reference);
  EXPECT_EQ(file.modes, model.modes);
  EXPECT_EQ(file.disturbance, model.disturbance);
  EXPECT_EQ(file.faults, model.faults);
  EXPECT_EQ(file.uncertainty, model.uncertainty);
  EXPECT_EQ(file.initial, model.initial);
  EXPECT_EQ(file.controller.gains, model.controller.gains);
  EXPECT_EQ(file.controller, model.controller);
  EXPECT_EQ(file, model);
}

TEST_P(PresetFile, RoundTripsThroughJson) {
  const Scenario sc = load_scenario("paper-case" + std::to_string(GetParam()));
  const json j = scenario_to_json(sc);
  EXPECT_EQ(scenario_from_json(j), sc);
  EXPECT_EQ(scenario_from_text(j.dump()), sc);
}

INSTANTIATE_TEST_SUITE_P(Cases, PresetFile, ::testing::Values(1, 2, 3, 4, 5));

TEST(ScenarioCodec, EveryFeatureRoundTrips) {
  Scenario sc = load_scenario("paper-case3");
  sc.train.max_motor_force = 4e4;
  sc.train.traction.max_force = 3e4;
  sc.train.traction.power = 5e5;
  sc.train.braking.table = {{0, 2e4}, {30, 2e4}, {90, 7e3}};
  sc.train.traction_efficiency = 0.9;
  sc.train.regen_efficiency = 0.0;
  sc.limits.comfort_jerk = 0.6;
  sc.controller.anti_windup = AntiWindupKind::freeze;
  sc.controller.projection = ProjectionSpec{1e3, 1e5, 0.01, 0.2};
  sc.controller.sigma = 0.01;
  sc.controller.switching = SwitchingKind::sat;
  sc.controller.eps = 2e-3;
  sc.controller.sampling = SamplingKind::zoh;
  sc.controller.mass_max = 5e5;
  sc.controller.max_failed_motors = 2;
  sc.controller.kp = 1.0;
  FaultSpec loe;
  loe.motor = 4;
  loe.from = 10;
  loe.to = 20;
  loe.kind = FaultSpec::Kind::effectiveness;
  loe.effectiveness = 0.3;
  FaultSpec lock;
  lock.motor = 5;
  lock.from = 30;
  lock.kind = FaultSpec::Kind::lock_in_place;
  sc.faults.push_back(loe);
  sc.faults.push_back(lock);
  GainUpdate g;
  g.r2 = 3.0;
  g.switching = "sign";
  FaultSpec stuck;
  stuck.motor = 9;
  stuck.from = 50;
  stuck.to = 60;
  stuck.force = constant_signal(1e5);
  sc.schedule = {{40, g}, {50, InjectFault{stuck}}, {55, RepairFault{4}}};
  sc.modes[1].mass = 4.2e5;
  sc.modes[2].ramp[static_cast<int>(RampedParam::D)] = 2.0;
  // The rest of the controller's options, the uncertainty, an unknown bound, settings left to
  // their derived values.
  sc.controller.paper_signs = true;
  sc.controller.nonlinear_damping = true;
  sc.controller.k1 = 2e-3;
  sc.controller.k2 = 3e-6;
  sc.controller.unknown_disturbance_bounds = true;
  sc.controller.gains.xi.reset();
  sc.controller.delta0.reset();
  sc.uncertainty.delta_b = Signal{{SignalTerm::sine(1e-6, 0.02)}};
  sc.uncertainty.delta_c = Signal{{SignalTerm::exp_rise(1e-7, 0.5)}};
  sc.disturbance[0].bound.reset();
  sc.faults[0].unparam_bound.reset();
  sc.reference.x0 = 3.0;
  // A mode by position after the time modes, with a ramp in metres.
  ModeSpec by_position = sc.modes[2];
  by_position.from = 0.0;
  by_position.at_position = 61234.5;
  by_position.ramp[static_cast<int>(RampedParam::theta)] = 400.0;
  sc.modes.push_back(by_position);
  sc.limits = {20.0, 150.0};
  sc.description = "every feature";
  ASSERT_TRUE(validate(sc).empty());
  EXPECT_EQ(scenario_from_json(scenario_to_json(sc)), sc);
  EXPECT_EQ(scenario_from_text(scenario_to_json(sc).dump()), sc);
}

// A projection without its maxima (none: +infinity) is written with null there, and null reads
// back as none; a projection not given is null.
TEST(ScenarioCodec, AProjectionsOpenMaximaAreNull) {
  Scenario sc;
  EXPECT_EQ(scenario_to_json(sc)["controller"]["projection"], json(nullptr));
  sc.controller.projection = ProjectionSpec{1e3, kInf, 0.01, kInf};
  const json j = scenario_to_json(sc);
  EXPECT_EQ(j["controller"]["projection"].dump(), R"({"rho_knu_max":null,"rho_knu_min":0.01,"rho_max":null,"rho_min":1000.0})");
  EXPECT_EQ(scenario_from_text(j.dump()), sc);
  const Scenario read = scenario_from_text(R"({"controller": {"projection": {"rho_min": 5, "rho_knu_max": null}}})");
  ASSERT_TRUE(read.controller.projection);
  EXPECT_EQ(*read.controller.projection, (ProjectionSpec{5, kInf, 0, kInf}));
}

// The defaults live in the engine: the JSON {} is a default-constructed Scenario, field by field
// and run by run.
TEST(ScenarioDefaults, EmptyObjectIsTheDefaultScenario) {
  const Scenario sc = scenario_from_text("{}");
  EXPECT_EQ(sc, Scenario{});
  EXPECT_EQ(sc.duration, 2000.0);
  EXPECT_EQ(sc.dt, 1e-3);
  EXPECT_EQ(sc.output_every, 0.1);
  EXPECT_EQ(sc.train.motors, 16);
  EXPECT_EQ(sc.reference, paper_reference());
  EXPECT_EQ(sc.modes, std::vector<ModeSpec>{paper_mode()});
  EXPECT_EQ(sc.controller.kind, ControllerKind::adaptive);
  EXPECT_NEAR(*effective_controller(sc).gains.rho, 3.265e5, 1e2);  // Theorem 1 for M = 400 t
  EXPECT_TRUE(validate(sc).empty());
}

TEST(ScenarioDefaults, EmptyObjectRunsBitForBitAsTheDefaultScenario) {
  Scenario cpp;
  cpp.duration = 300;
  Scenario file = scenario_from_text(R"({"duration": 300})");
  Simulation a(cpp), b(file);
  while (!a.done()) {
    a.step();
    b.step();
    ASSERT_EQ(std::memcmp(&a.point(), &b.point(), sizeof(StepPoint)), 0) << "t = " << a.time();
  }
  EXPECT_TRUE(b.done());
  EXPECT_EQ(a.steps(), 300000u);
  EXPECT_EQ(a.status().state, RunState::finished);
}

// Gains that scale with the train do so whether the scenario comes from C++ or from a file.
TEST(ScenarioDefaults, GainsScaleWithTheTrainInCppAndInFiles) {
  const Scenario file = scenario_from_text(R"({"train": {"mass": 2e5, "motors": 8},
                                               "controller": {"failure_compensation": true}})");
  Scenario cpp;
  cpp.train.mass = 2e5;
  cpp.train.motors = 8;
  cpp.controller.failure_compensation = true;
  EXPECT_EQ(file, cpp);
  const ControllerSpec c = effective_controller(cpp);
  EXPECT_NEAR(*c.gains.rho, 0.1 * 2e5 / 8 / (0.35 * 0.35), 1e-9);
  EXPECT_NEAR(*c.gains.xi, 20 * 2e5, 1e-9);
  EXPECT_NEAR(*c.gains.rho_knu, 0.5 * 2e5 / (8 * 2e5 * 2e5), 1e-18);
  // A gain given keeps its value; null asks for the scaled one again.
  const Scenario given = scenario_from_text(R"({"controller": {"gains": {"rho": 5, "xi": null}}})");
  EXPECT_EQ(*effective_controller(given).gains.rho, 5.0);
  EXPECT_EQ(*effective_controller(given).gains.xi, 20 * 4e5);
  EXPECT_EQ(scenario_from_json(scenario_to_json(given)), given);
}

// Every mistake of a file is reported, each naming its field, in reading order; rules about
// fields that could not be read are left out (they would judge defaults nobody wrote).
TEST(ScenarioCodec, EveryMistakeIsReported) {
  json j = json::parse(std::string(preset_text("paper-case2")));
  j.merge_patch(json::parse(R"({"dt": "small", "train": {"wheels": 8}, "initial": {"x": "far", "estimate_ratio": 0},
                                "controller": {"r1": -1, "gains": {"rho": -5, "gamma": 1}},
                                "limits": {"max_abs_e": 0}})"));
  j["modes"][1]["theta_deg"] = 95;
  j["faults"][0]["effectiveness"] = 0.5;  // besides its force
  try {
    scenario_from_json(j);
    FAIL() << "accepted";
  } catch (const Refusal& e) {
    std::vector<std::string> paths;
    for (const Error& err : e.errors()) {
      paths.push_back(err.path);
      EXPECT_EQ(err.kind, ErrorKind::invalid);
      EXPECT_FALSE(err.message.empty());
    }
    // Reading errors first, in the file's order, then the rules of the sections that read
    // cleanly (modes, limits); the initial state and the controller wait for their own reading
    // errors to be fixed.
    const std::vector<std::string> expected = {"dt",        "train.wheels",           "faults[0].force",
                                               "initial.x", "controller.gains.gamma", "modes[1].theta_deg",
                                               "limits.max_abs_e"};
    EXPECT_EQ(paths, expected);
    EXPECT_EQ(e.path(), "dt");
  }
  // Once the controller reads cleanly, its rules are reported too.
  j["controller"]["gains"].erase("gamma");
  try {
    scenario_from_json(j);
    FAIL();
  } catch (const Refusal& e) {
    std::vector<std::string> paths;
    for (const Error& err : e.errors()) paths.push_back(err.path);
    const std::vector<std::string> expected = {"dt",        "train.wheels",       "faults[0].force",
                                               "initial.x", "modes[1].theta_deg", "limits.max_abs_e"};
    EXPECT_EQ(paths, expected) << "the train did not read: the controller's rules (A1) depend on it";
  }
  j["train"].erase("wheels");
  try {
    scenario_from_json(j);
    FAIL();
  } catch (const Refusal& e) {
    std::vector<std::string> paths;
    for (const Error& err : e.errors()) paths.push_back(err.path);
    const std::vector<std::string> expected = {"dt",          "faults[0].force",      "initial.x", "modes[1].theta_deg",
                                               "controller.r1", "controller.gains.rho", "limits.max_abs_e"};
    EXPECT_EQ(paths, expected);
  }
}

TEST(ScenarioCodec, SignalShorthands) {
  EXPECT_EQ(signal_from_json(json(5.0), "s"), constant_signal(5.0));
  EXPECT_EQ(signal_from_json(json::parse(R"({"const": 2})"), "s"), constant_signal(2.0));
  const Signal s = signal_from_json(json::parse(R"([{"sine": {"amp": 1, "omega": 2}}, {"exp_rise": {"amp": 3, "rate": 4}}])"), "s");
  ASSERT_EQ(s.terms.size(), 2u);
  EXPECT_EQ(s.terms[0].phase, 0.0);
  EXPECT_EQ(s.terms[1].kind, SignalTerm::Kind::exp_rise);
}

/// One bad input: a JSON merge patch on paper-case2, the path the error must name, and a word
/// the message must contain.
struct BadCase {
  const char* patch;
  const char* path;
  const char* words;
};

class RejectsBadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(RejectsBadScenario, NamingTheField) {
  const BadCase& c = GetParam();
  json j = json::parse(std::string(preset_text("paper-case2")));
  j.merge_patch(json::parse(c.patch));
  try {
    scenario_from_json(j);
    FAIL() << "accepted " << c.patch;
  } catch (const Refusal& e) {
    EXPECT_EQ(e.path(), c.path) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << "message: " << e.what();
  }
}

const BadCase kBadScenarios[] = {
    {R"({"duration": -1})", "duration", "> 0"},
    {R"({"duration": "long"})", "duration", "number"},
    {R"({"dt": 0})", "dt", "> 0"},
    {R"({"dt": 5000})", "dt", "exceed"},
    {R"({"output_every": 0.0001})", "output_every", ">= dt"},
    {R"({"output_every": -0.1})", "output_every", "> 0"},
    {R"({"name": 7})", "name", "string"},
    {R"({"unknown_field": 1})", "unknown_field", "unknown field"},
    {R"({"train": {"motors": 0}})", "train.motors", ">= 1"},
    {R"({"train": {"motors": 2.5}})", "train.motors", "integer"},
    {R"({"train": {"mass": -4}})", "train.mass", "> 0"},
    {R"({"train": {"max_motor_force": 0}})", "train.max_motor_force", "> 0"},
    {R"({"train": {"wheels": 8}})", "train.wheels", "unknown field"},
    {R"({"train": {"traction_efficiency": 0}})", "train.traction_efficiency", "in (0, 1]"},
    {R"({"train": {"traction_efficiency": 1.2}})", "train.traction_efficiency", "in (0, 1]"},
    {R"({"train": {"regen_efficiency": -0.1}})", "train.regen_efficiency", "in [0, 1]"},
    {R"({"train": {"regen_efficiency": "some"}})", "train.regen_efficiency", "number"},
    {R"({"limits": {"comfort_jerk": 0}})", "limits.comfort_jerk", "> 0"},
    {R"({"train": {"traction": {"max_force": 3e4, "power": 0}}})", "train.traction.power", "must be > 0"},
    {R"({"train": {"traction": {"max_force": -1}}})", "train.traction.max_force", "must be > 0"},
    {R"({"train": {"braking": {"power": 5e5}}})", "train.braking.max_force", "required with power"},
    {R"({"train": {"traction": {"power": "lots"}}})", "train.traction.power", "number"},
    {R"({"train": {"traction": {"max_force": 3e4, "table": [{"v": 0, "force": 1}, {"v": 9, "force": 1}]}}})",
     "train.traction.table", "not both"},
    {R"({"train": {"traction": {"table": [{"v": 0, "force": 1}]}}})", "train.traction.table", "at least 2"},
    {R"({"train": {"braking": {"table": [{"v": 1, "force": 1}, {"v": 9, "force": 1}]}}})",
     "train.braking.table[0].v", "v = 0"},
    {R"({"train": {"traction": {"table": [{"v": 0, "force": 1}, {"v": 9, "force": 1}, {"v": 9, "force": 0}]}}})",
     "train.traction.table[2].v", "greater than the previous"},
    {R"({"train": {"traction": {"table": [{"v": 0, "force": 1}, {"v": 9, "force": -1}]}}})",
     "train.traction.table[1].force", ">= 0"},
    {R"({"train": {"traction": {"table": [{"v": 0, "force": 1}, {"v": 9}]}}})", "train.traction.table[1].force", "required"},
    {R"({"train": {"traction": {"table": [{"v": 0, "force": 1, "slip": 2}, {"v": 9, "force": 1}]}}})",
     "train.traction.table[0].slip", "unknown field"},
    {R"({"train": {"traction": {"kind": "diesel"}}})", "train.traction.kind", "unknown field"},
    {R"({"controller": {"anti_windup": "clamp"}})", "controller.anti_windup", "\"none\" or \"freeze\""},
    {R"({"reference": {"transitions": [{"t0": 10, "t1": 5, "v0": 0, "v1": 1}]}})", "reference.transitions[0].t1", "greater than t0"},
    {R"({"reference": {"transitions": [{"t0": 0, "t1": 5, "v0": 0, "v1": 1}, {"t0": 6, "t1": 9, "v0": 2, "v1": 0}]}})",
     "reference.transitions[1].v0", "previous"},
    {R"({"reference": {"transitions": [{"t0": 0, "t1": 5, "v0": 0}]}})", "reference.transitions[0].v1", "required"},
    {R"({"modes": []})", "modes", "at least one"},
    {R"({"modes": [{"from": 3}]})", "modes[0].from", "start at 0"},
    {R"({"modes": [{"from": 0}, {"from": 0}]})", "modes[1].from", "overlaps"},
    {R"({"modes": [{"from": 0}, {"a": 1}]})", "modes[1].from", "required"},
    {R"({"modes": [{"from": 0, "theta_deg": 95}]})", "modes[0].theta_deg", "90"},
    {R"({"modes": [{"from": 0, "ramp": {"theta": -1}}]})", "modes[0].ramp.theta", ">= 0"},
    {R"({"modes": [{"from": 0, "ramp": {"spin": 1}}]})", "modes[0].ramp.spin", "unknown field"},
    {R"({"modes": [{"from": 0, "ramp": {"c": 10}}, {"from": 5}]})", "modes[0].ramp.c", "before the next mode"},
    {R"({"modes": [{"from": 0}, {"at_position": 500}, {"at_position": 400}]})", "modes[2].at_position", "must be increasing"},
    {R"({"modes": [{"at_position": 0}]})", "modes[0].at_position", "first mode"},
    {R"({"modes": [{"from": 0}, {"from": 5, "at_position": 5}]})", "modes[1].from", "not both"},
    {R"({"modes": [{"from": 0}, {"at_position": "km 5"}]})", "modes[1].at_position", "number"},
    {R"({"modes": [{"from": 0}, {"at_position": 100, "ramp": {"theta": 500}}, {"at_position": 400}]})", "modes[1].ramp.theta",
     "before the next mode"},
    {R"({"disturbance": [{"from": 5, "to": 2, "signal": 0}]})", "disturbance[0].to", "greater than from"},
    {R"({"disturbance": [{"from": 0, "bound": -1, "signal": 0}]})", "disturbance[0].bound", ">= 0"},
    {R"({"disturbance": [{"from": 0}]})", "disturbance[0].signal", "required"},
    {R"({"disturbance": [{"from": 0, "signal": [{"sine": {"amp": 1}}]}]})", "disturbance[0].signal[0].sine.omega", "required"},
    {R"({"disturbance": [{"from": 0, "signal": [{"cosine": 1}]}]})", "disturbance[0].signal[0].cosine", "unknown field"},
    {R"({"disturbance": [{"from": 0, "signal": [{"exp_rise": {"amp": 1, "rate": -2}}]}]})", "disturbance[0].signal[0].exp_rise.rate", ">= 0"},
    {R"({"disturbance": [{"from": 0, "signal": "windy"}]})", "disturbance[0].signal", "signal"},
    {R"({"faults": [{"motor": 17, "from": 1}]})", "faults[0].motor", "out of range"},
    {R"({"faults": [{"motor": 0, "from": 1}]})", "faults[0].motor", "out of range"},
    {R"({"faults": [{"from": 1}]})", "faults[0].motor", "required"},
    {R"({"faults": [{"motor": 1}]})", "faults[0].from", "required"},
    {R"({"faults": [{"motor": 1, "from": 5, "to": 5}]})", "faults[0].to", "greater than from"},
    {R"({"faults": [{"motor": 1, "from": 5, "effectiveness": 1.5}]})", "faults[0].effectiveness", "[0, 1]"},
    {R"({"faults": [{"motor": 1, "from": 5, "lock_in_place": false}]})", "faults[0].lock_in_place", "true"},
    {R"({"faults": [{"motor": 1, "from": 5, "force": 1, "effectiveness": 0.5}]})", "faults[0].force", "only one"},
    {R"({"faults": [{"motor": 1, "from": 5, "unparam_bound": -3}]})", "faults[0].unparam_bound", ">= 0"},
    {R"({"faults": [{"motor": 2, "from": 5, "to": 50}, {"motor": 2, "from": 40}]})", "faults[1].from", "overlaps"},
    {R"({"uncertainty": {"delta_b": [{"sine": {"amp": 1, "omega": "fast"}}]}})", "uncertainty.delta_b[0].sine.omega", "number"},
    {R"({"initial": {"estimate_ratio": 0}})", "initial.estimate_ratio", "> 0"},
    {R"({"initial": {"x": "far"}})", "initial.x", "number"},
    {R"({"controller": {"kind": "magic"}})", "controller.kind", "unknown controller kind"},
    {R"({"controller": {"r1": -1}})", "controller.r1", "> 0"},
    {R"({"controller": {"r2": 0}})", "controller.r2", "> 0"},
    {R"({"controller": {"gains": {"rho": -5}}})", "controller.gains.rho", ">= 0"},
    {R"({"controller": {"gains": {"gamma": 1}}})", "controller.gains.gamma", "unknown field"},
    {R"({"controller": {"switching": {"kind": "tanh"}}})", "controller.switching.kind", "sign"},
    {R"({"controller": {"switching": {"eps": 0}}})", "controller.switching.eps", "> 0"},
    {R"({"controller": {"nonlinear_damping": {"k1": -1}}})", "controller.nonlinear_damping.k1", ">= 0"},
    {R"({"controller": {"failure_compensation": "yes"}})", "controller.failure_compensation", "true or false"},
    {R"({"controller": {"bounds": {"max_failed_motors": 16}}})", "controller.bounds.max_failed_motors", "A1"},
    {R"({"controller": {"bounds": {"delta0": -1}}})", "controller.bounds.delta0", ">= 0"},
    {R"({"controller": {"basis": [1, 2, 3, 4, 5, 6, 7]}})", "controller.basis", "at most 6"},
    {R"({"controller": {"projection": {"rho_min": 5, "rho_max": 1}}})", "controller.projection.rho_max", "rho_min"},
    {R"({"controller": {"sampling": "sometimes"}})", "controller.sampling", "zoh"},
    {R"({"schedule": [{"at": 5, "op": "launch"}]})", "schedule[0].op", "fault, repair or gains"},
    {R"({"schedule": [{"op": "gains", "r2": 2}]})", "schedule[0].at", "required"},
    {R"({"schedule": [{"at": 5, "op": "gains", "r2": -2}]})", "schedule[0].r2", "> 0"},
    {R"({"schedule": [{"at": 5, "op": "fault", "motor": 99}]})", "schedule[0].motor", "out of range"},
    {R"({"schedule": [{"at": 9, "op": "repair", "id": 1}, {"at": 5, "op": "repair", "id": 2}]})", "schedule[1].at", "sorted"},
    {R"({"schedule": [{"at": 5, "op": "gains", "bogus": 2}]})", "schedule[0].bogus", "unknown field"},
    // paper-case2 defines three faults, ids 1..3.
    {R"({"schedule": [{"at": 5, "op": "repair", "id": 4}]})", "schedule[0].id", "ids 1..3"},
    {R"({"schedule": [{"at": 5, "op": "repair", "fault_id": 0}]})", "schedule[0].id", "no fault with id 0"},
    {R"({"schedule": [{"at": 5, "op": "fault", "motor": 2, "force": 0}, {"at": 6, "op": "repair", "id": 5}]})",
     "schedule[1].id", "ids 1..4"},
    {R"({"schedule": [{"at": 5, "op": "repair", "id": 1, "fault_id": 1}]})", "schedule[0].fault_id", "not both"},
    {R"({"schedule": [{"at": 5, "op": "fault", "motor": 2, "force": 0, "id": 2}]})", "schedule[0].id", "already faults[1]'s"},
    {R"({"faults": [{"motor": 1, "from": 600, "force": 0}, {"motor": 2, "from": 600, "force": 0, "id": 1}]})", "faults[1].id",
     "already faults[0]'s"},
    {R"({"limits": {"max_abs_e": 0}})", "limits.max_abs_e", "> 0"},
};

std::string case_name(const ::testing::TestParamInfo<BadCase>& info) {
  std::string name = std::to_string(info.index) + "_";
  for (const char* p = info.param.path; *p; ++p) name += std::isalnum(static_cast<unsigned char>(*p)) ? *p : '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, RejectsBadScenario, ::testing::ValuesIn(kBadScenarios), case_name);

TEST(ScenarioCodec, AScheduledRepairNamesItsFaultWithIdOrFaultId) {
  json j = json::parse(std::string(preset_text("paper-case2")));
  j["schedule"] = json::parse(R"([{"at": 5, "op": "repair", "id": 2}, {"at": 6, "op": "repair", "fault_id": 3}])");
  const Scenario sc = scenario_from_json(j);
  ASSERT_EQ(sc.schedule.size(), 2u);
  ASSERT_TRUE(std::holds_alternative<RepairFault>(sc.schedule[0].command));
  ASSERT_TRUE(std::holds_alternative<RepairFault>(sc.schedule[1].command));
  EXPECT_EQ(std::get<RepairFault>(sc.schedule[0].command).id, 2);
  EXPECT_EQ(std::get<RepairFault>(sc.schedule[1].command).id, 3);
}

TEST(ScenarioCodec, MalformedJsonIsReported) {
  try {
    scenario_from_text("{\"duration\": 20");
    FAIL();
  } catch (const Refusal& e) {
    EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos);
  }
}

TEST(ScenarioCodec, NumbersBeyondDoubleAreRejected) {
  try {
    scenario_from_text(R"({"duration": 1e400})");
    FAIL();
  } catch (const Refusal& e) {
    EXPECT_NE(std::string(e.what()).find("overflow"), std::string::npos) << e.what();
  }
}

TEST(ScenarioCodec, UnknownPresetOrFileIsNamed) {
  try {
    load_scenario("paper-case9");
    FAIL();
  } catch (const Refusal& e) {
    EXPECT_EQ(e.path(), "scenario");
    EXPECT_EQ(e.error().message,
              "\"paper-case9\" is neither a readable file nor a preset (paper-case1, paper-case2, paper-case3, paper-case4, "
              "paper-case5-scaled, paper-case5)");
  }
}

}  // namespace
}  // namespace hstsim::codec
