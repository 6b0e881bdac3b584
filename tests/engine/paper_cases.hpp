#pragma once
// The paper's Section VIII scenarios with the settings of engine/MODEL.md ("The presets"),
// transcribed in C++ independently of the JSON presets under assets/scenarios (a test checks
// that the two agree field by field).

#include <string>

#include "engine/core/scenario.hpp"

namespace hstsim::fixtures {

inline Scenario paper_case(int k) {
  Scenario sc;
  sc.name = "paper-case" + std::to_string(k);
  sc.duration = 2000.0;
  sc.dt = 1e-3;
  sc.output_every = 0.1;
  sc.train.mass = 4.0e5;
  sc.train.motors = 16;
  sc.train.max_motor_force = kInf;
  sc.reference.x0 = 0.0;
  sc.reference.transitions = {{0, 300, 0, 50}, {500, 700, 50, 80}, {1300, 1500, 80, 50}, {1700, 2000, 50, 0}};
  const double a = 8.63e-3, b = 7.295e-6, c = 1.12e-6;
  ModeSpec m1{0, 0, a, b, c, 0, 0, {}, std::nullopt};
  ModeSpec m2{400, 0, a, b, 9.12e-6, 0, 0, {}, std::nullopt};
  ModeSpec m3{800, 0, a, b, c, 0.018, 0.34, {}, std::nullopt};
  m3.ramp[static_cast<int>(RampedParam::theta)] = 4.0;
  ModeSpec m4{1400, 0, a, b, c, 0, 0, {}, std::nullopt};
  sc.modes = {m1, m2, m3, m4};

  const Signal sine100{{SignalTerm::sine(100, 0.03)}};
  const Signal rise200{{SignalTerm::exp_rise(200, 10)}};
  if (k != 4) {
    sc.disturbance = {{0, 400, 100.0, sine100}, {400, 800, 200.0, rise200}, {800, 1400, 100.0, constant_signal(100)},
                      {1400, kInf, 0.0, constant_signal(0)}};
  } else {
    const SignalTerm extra = SignalTerm::sine(500, 0.09);
    Signal s1 = sine100, s2 = rise200, s3 = constant_signal(100);
    s1.terms.push_back(extra);
    s2.terms.push_back(extra);
    s3.terms.push_back(extra);
    sc.disturbance = {{0, 400, std::nullopt, s1}, {400, 800, std::nullopt, s2}, {800, 1200, std::nullopt, s3},
                      {1200, kInf, std::nullopt, constant_signal(0)}};
  }

  ControllerSpec& ctl = sc.controller;
  ctl.kind = ControllerKind::adaptive;
  ctl.r1 = 1.0;
  ctl.r2 = 2.0;
  if (k >= 2) {
    // (67): one motor, stuck at 2e5 N, then 2e5 (1 + sin(0.05 t - 30)), then total failure.
    FaultSpec f1, f2, f3;
    f1.motor = f2.motor = f3.motor = 1;
    f1.from = 600;
    f1.to = 1000;
    f1.force = constant_signal(2e5);
    f2.from = 1000;
    f2.to = 1200;
    f2.force = Signal{{SignalTerm::constant(2e5), SignalTerm::sine(2e5, 0.05, -30)}};
    f3.from = 1200;
    f3.to = kInf;
    f3.force = constant_signal(0);
    if (k == 3) {
      for (FaultSpec* f : {&f1, &f2, &f3}) {
        f->unparam = Signal{{SignalTerm::sine(3e4, 0.07)}};
        f->unparam_bound = 3e4;
      }
      ctl.delta0 = 3e4;
    }
    sc.faults = {f1, f2, f3};
    ctl.failure_compensation = true;
    ctl.basis = {Signal{{SignalTerm::sine(1, 0.05, -30)}}};
    ctl.gains.rho = 2.041e4;
  } else {
    ctl.gains.rho = 3.265e5;
  }
  ctl.gains.xi = 8.0e6;
  ctl.gains.rho_knu = 3.125e-7;
  if (k == 4) ctl.unknown_disturbance_bounds = true;
  if (k == 5) {
    sc.uncertainty.delta_b = Signal{{SignalTerm::sine(1e-3, 0.02)}};
    sc.uncertainty.delta_c = Signal{{SignalTerm::sine(1e-3, 0.02)}};
    ctl.nonlinear_damping = true;
  }
  const double x0[] = {0.55, -0.55, 0.0, -0.65, -0.45};
  sc.initial = {x0[k - 1], 0.0, k == 2 ? 0.8 : 0.9};
  return sc;
}

}  // namespace hstsim::fixtures
