#include "engine/core/run_metrics.hpp"

#include <algorithm>
#include <cmath>


namespace hstsim {

namespace {
constexpr double kJoulesPerKwh = 3.6e6;
}  // namespace

void MetricsAccumulator::set_efficiencies(double traction, double regen) {
  traction_efficiency_ = traction;
  regen_efficiency_ = regen;
}

void MetricsAccumulator::set_comfort_jerk(double limit) { comfort_jerk_ = limit; }

void MetricsAccumulator::set_stations(std::vector<double> positions) {
  stops_ = std::move(positions);
  m_.stations.assign(stops_.size(), StationMetrics{});
  for (std::size_t i = 0; i < stops_.size(); ++i) m_.stations[i].position = stops_[i];
  dwelling_.assign(stops_.size(), 0);
}

void MetricsAccumulator::add(const StepPoint& p, double h) {
  const double ae = std::abs(p.e);
  const double power = p.F * p.v;  // W at the wheel
  if (first_) {
    t_first_ = p.t;
    first_ = false;
    window_t_ = p.t;
    window_v_ = p.v;
  } else {
    traction_j_ += 0.5 * (std::max(prev_power_, 0.0) + std::max(power, 0.0)) * h;
    braking_j_ += 0.5 * (std::max(-prev_power_, 0.0) + std::max(-power, 0.0)) * h;
    distance_m_ += 0.5 * (std::abs(prev_speed_) + std::abs(p.v)) * h;
  }
  prev_power_ = power;
  prev_speed_ = p.v;
  m_.max_abs_e = std::max(m_.max_abs_e, ae);
  if (p.t >= 100.0) m_.max_abs_e_after_100s = std::max(m_.max_abs_e_after_100s, ae);
  m_.final_abs_e = ae;
  m_.max_abs_ev = std::max(m_.max_abs_ev, std::abs(p.ev));
  m_.max_abs_F = std::max(m_.max_abs_F, std::abs(p.F));
  sum_e2_dt_ += p.e * p.e * h;
  time_ += h;
  const int sign = (p.nu0 > 0) - (p.nu0 < 0);
  if (sign != 0) {
    if (last_sign_ != 0 && sign != last_sign_) ++sign_changes_;
    last_sign_ = sign;
  }
  if (p.saturated != 0) m_.saturated_s += h;
  if (h > 0) ++m_.steps;
  ++points_;
  m_.sim_time = p.t - t_first_;
  add_jerk(p);
  if (!stops_.empty()) add_stations(p);
}

void MetricsAccumulator::add_jerk(const StepPoint& p) {
  const double len = p.t - window_t_;
  // The grid's times are k dt in floating point: a window of 100 steps of 1 ms may come out a
  // few ulps short of 0.1 s.
  if (!(len >= kJerkWindow * (1.0 - 1e-9))) return;
  const double a = (p.v - window_v_) / len;
  if (have_a_) {
    const double between = 0.5 * (len + last_len_);  // s, from one window's middle to the next's
    const double jerk = (a - last_a_) / between;
    m_.max_abs_jerk = std::max(m_.max_abs_jerk, std::abs(jerk));
    sum_j2_dt_ += jerk * jerk * between;
    jerk_time_ += between;
    if (std::abs(jerk) > comfort_jerk_) m_.jerk_above_comfort_s += between;
  }
  have_a_ = true;
  last_a_ = a;
  last_len_ = len;
  window_t_ = p.t;
  window_v_ = p.v;
}

void MetricsAccumulator::add_stations(const StepPoint& p) {
  const bool at_rest = std::abs(p.v) <= kRestSpeed;
  const bool reference_at_rest = std::abs(p.vm) <= kRestSpeed;
  for (std::size_t i = 0; i < stops_.size(); ++i) {
    StationMetrics& s = m_.stations[i];
    if (std::isnan(s.reference_arrival) && reference_at_rest && std::abs(p.xm - stops_[i]) <= kStopTolerance) {
      s.reference_arrival = p.t;
      if (!std::isnan(s.arrival)) s.delay = s.arrival - s.reference_arrival;
    }
    if (dwelling_[i]) {
      if (at_rest) s.dwell = p.t - s.arrival;
      else dwelling_[i] = 0;
    } else if (std::isnan(s.arrival) && at_rest && std::abs(p.x - stops_[i]) <= kStopTolerance) {
      s.arrival = p.t;
      s.delay = p.t - s.reference_arrival;  // NaN while the reference has not arrived
      s.stop_error = p.x - stops_[i];
      s.dwell = 0.0;
      dwelling_[i] = 1;
    }
  }
}

void MetricsAccumulator::add(const Simulation& sim, double h) {
  const Scenario& sc = sim.scenario();
  if (!configured_) {
    configured_ = true;
    set_efficiencies(sc.train.traction_efficiency, sc.train.regen_efficiency);
    set_comfort_jerk(sc.limits.comfort_jerk);
    if (sc.line) {
      std::vector<double> stops;
      for (const LineStation& s : sc.line->stations) stops.push_back(s.position);
      set_stations(std::move(stops));
    }
  }
  add(sim.point(), h);
  const int n = sc.train.motors;
  if (m_.saturated_s_per_motor.empty()) m_.saturated_s_per_motor.assign(n, 0.0);
  if (sim.point().saturated == 0) return;
  for (int j = 0; j < n; ++j)
    if (sim.motor_commanded(j)) m_.saturated_s_per_motor[j] += h;
}

RunMetrics MetricsAccumulator::result() const {
  RunMetrics r = m_;
  r.rms_e = time_ > 0 ? std::sqrt(sum_e2_dt_ / time_) : std::abs(m_.final_abs_e);
  r.chattering_hz = r.sim_time > 0 ? static_cast<double>(sign_changes_) / r.sim_time : 0.0;
  r.traction_energy_kwh = traction_j_ / kJoulesPerKwh;
  r.braking_energy_kwh = braking_j_ / kJoulesPerKwh;
  r.energy_drawn_kwh = r.traction_energy_kwh / traction_efficiency_;
  r.energy_returned_kwh = r.braking_energy_kwh * regen_efficiency_;
  r.energy_net_kwh = r.energy_drawn_kwh - r.energy_returned_kwh;
  r.distance_km = distance_m_ / 1000.0;
  r.energy_net_kwh_per_km = distance_m_ > 0 ? r.energy_net_kwh / r.distance_km : 0.0;
  r.rms_jerk = jerk_time_ > 0 ? std::sqrt(sum_j2_dt_ / jerk_time_) : 0.0;
  for (const StationMetrics& s : r.stations) {
    if (std::isnan(s.arrival)) {
      ++r.stations_missed;
      continue;
    }
    if (!std::isnan(s.delay))
      r.worst_delay_s = std::isnan(r.worst_delay_s) ? s.delay : std::max(r.worst_delay_s, s.delay);
    r.worst_stop_error_m = std::isnan(r.worst_stop_error_m) ? std::abs(s.stop_error)
                                                            : std::max(r.worst_stop_error_m, std::abs(s.stop_error));
  }
  return r;
}

}  // namespace hstsim
