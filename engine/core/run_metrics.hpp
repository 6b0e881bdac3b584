#pragma once
// Figures of merit over a run, accumulated at every step point (full rate, not the trace): how
// well the train follows x_m, and what a railway engineer judges besides (engine/MODEL.md,
// "Energy, comfort and stops"): energy at the wheel and from the line, jerk, the stops.

#include <cstdint>
#include <vector>

#include "engine/core/simulation.hpp"

namespace hstsim {

/// The ride's acceleration is the mean over windows of at least this length [s], as a comfort
/// accelerometer's low-pass would see it: the sign laws switch the force every step, which the
/// car body's suspension and the passengers do not feel as jerk, and a step of a few ns at a
/// switching instant would turn a force step into an arbitrarily large jerk.
inline constexpr double kJerkWindow = 0.1;
/// A train is at rest below this speed [m/s] ...
inline constexpr double kRestSpeed = 0.01;
/// ... and at a stop within this distance [m] of it: wide enough that a stop some metres off the
/// mark still counts as an arrival, with its stopping error.
inline constexpr double kStopTolerance = 10.0;

/// One stop as the train made it; arrival NaN (and the rest NaN) while it has not arrived. The
/// reference's arrival is found by the same rule on (xm, vm): a raised-cosine stop creeps below
/// kRestSpeed seconds before its exact end, and the train's arrival is found that way too.
struct StationMetrics {
  double position = 0.0;            // m along the line
  double arrival = kNaN;            // s, first time at rest within kStopTolerance of the stop
  double reference_arrival = kNaN;  // s, the same for the reference
  double delay = kNaN;              // s, arrival - reference_arrival (NaN until both)
  double stop_error = kNaN;         // m, x - position on arrival (+ beyond the mark)
  double dwell = kNaN;              // s, from arrival until the speed first exceeds kRestSpeed again
};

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
  // Energy: the wheel power F v integrated by the trapezoid rule, its positive and negative parts
  // apart; the line's side through the train's efficiencies (1 and 0 without Simulation).
  double traction_energy_kwh = 0.0;   // kWh, integral of max(F v, 0)
  double braking_energy_kwh = 0.0;    // kWh, integral of max(-F v, 0) (a magnitude)
  double energy_drawn_kwh = 0.0;      // kWh, traction / traction_efficiency
  double energy_returned_kwh = 0.0;   // kWh, braking x regen_efficiency
  double energy_net_kwh = 0.0;        // kWh, drawn - returned
  double distance_km = 0.0;           // km, integral of |v|
  double energy_net_kwh_per_km = 0.0; // kWh/km, net / distance (0 before the train moves)
  // Ride comfort over kJerkWindow windows.
  double max_abs_jerk = 0.0;          // m/s^3
  double rms_jerk = 0.0;              // m/s^3, time-weighted
  double jerk_above_comfort_s = 0.0;  // s, with |jerk| > limits.comfort_jerk (1 m/s^3 without Simulation)
  // Stops (a scenario with a line; empty and NaN otherwise).
  std::vector<StationMetrics> stations;
  double worst_delay_s = kNaN;        // s, the largest delay over the stops made
  double worst_stop_error_m = kNaN;   // m, the largest |stop_error| over the stops made
  int stations_missed = 0;            // stops not (yet) made
};

class MetricsAccumulator {
 public:
  /// Adds the step point reached by a step of length h (h = 0 for the initial point).
  void add(const StepPoint& p, double h);
  /// add(sim.point(), h), the per-motor saturation time, the train's efficiencies and comfort
  /// limit, and the stops of its line (taken from the scenario at the first call).
  void add(const Simulation& sim, double h);
  /// What add(StepPoint) uses where add(Simulation) reads the scenario.
  void set_efficiencies(double traction, double regen);
  void set_comfort_jerk(double limit);
  /// The stops' positions [m] along the line, in line order.
  void set_stations(std::vector<double> positions);
  RunMetrics result() const;

 private:
  void add_jerk(const StepPoint& p);
  void add_stations(const StepPoint& p);

  RunMetrics m_;
  double sum_e2_dt_ = 0.0;
  double time_ = 0.0;
  double t_first_ = 0.0;
  bool first_ = true;
  bool configured_ = false;
  int last_sign_ = 0;
  std::uint64_t sign_changes_ = 0;
  std::uint64_t points_ = 0;
  // Energy.
  double prev_power_ = 0.0;  // W
  double prev_speed_ = 0.0;  // m/s
  double traction_j_ = 0.0, braking_j_ = 0.0;  // J
  double distance_m_ = 0.0;                    // m
  double traction_efficiency_ = 1.0, regen_efficiency_ = 0.0;
  // Jerk: the window being filled starts at (window_t_, window_v_); the last closed one had mean
  // acceleration last_a_ over last_len_.
  double window_t_ = 0.0, window_v_ = 0.0;  // s, m/s
  double last_a_ = 0.0, last_len_ = 0.0;    // m/s^2, s
  bool have_a_ = false;
  double sum_j2_dt_ = 0.0, jerk_time_ = 0.0;
  double comfort_jerk_ = 1.0;  // m/s^3
  // Stops.
  std::vector<double> stops_;  // m
  std::vector<char> dwelling_;
};

}  // namespace hstsim
