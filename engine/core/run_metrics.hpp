#pragma once
// Figures of merit over a run, accumulated at every step point (full rate, not the trace).

#include <cstdint>
#include <vector>

#include "engine/core/simulation.hpp"

namespace hstsim {

struct RunMetrics {
  double max_abs_e = 0.0;             // m
  double rms_e = 0.0;                 // m, time-weighted over the run
  double max_abs_e_after_100s = 0.0;  // m, over [100 s, end]
  double final_abs_e = 0.0;           // m
  double max_abs_ev = 0.0;            // m/s
  double max_abs_F = 0.0;             // N
  double chattering_hz = 0.0;         // sign changes of nu0 per second of simulated time
  std::uint64_t steps = 0;
  double sim_time = 0.0;              // s simulated
  /// s, time with the commanded motors at an effort curve (StepPoint::saturated), counted by
  /// the step that ends saturated; per motor: while that motor follows the command (a failed
  /// motor is not commanded, so it never counts). Empty per-motor list without Simulation.
  double saturated_s = 0.0;
  std::vector<double> saturated_s_per_motor;
};

class MetricsAccumulator {
 public:
  /// Adds the step point reached by a step of length h (h = 0 for the initial point).
  void add(const StepPoint& p, double h);
  /// add(sim.point(), h), and the per-motor saturation time.
  void add(const Simulation& sim, double h);
  RunMetrics result() const;

 private:
  RunMetrics m_;
  double sum_e2_dt_ = 0.0;
  double time_ = 0.0;
  double t_first_ = 0.0;
  bool first_ = true;
  int last_sign_ = 0;
  std::uint64_t sign_changes_ = 0;
  std::uint64_t points_ = 0;
};

}  // namespace hstsim
