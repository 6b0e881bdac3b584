#include "engine/core/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace hstsim {

void MetricsAccumulator::add(const StepPoint& p, double h) {
  const double ae = std::abs(p.e);
  if (first_) {
    t_first_ = p.t;
    first_ = false;
  }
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
}

void MetricsAccumulator::add(const Simulation& sim, double h) {
  add(sim.point(), h);
  const int n = sim.scenario().train.motors;
  if (m_.saturated_s_per_motor.empty()) m_.saturated_s_per_motor.assign(n, 0.0);
  if (sim.point().saturated == 0) return;
  for (int j = 0; j < n; ++j)
    if (sim.motor_commanded(j)) m_.saturated_s_per_motor[j] += h;
}

RunMetrics MetricsAccumulator::result() const {
  RunMetrics r = m_;
  r.rms_e = time_ > 0 ? std::sqrt(sum_e2_dt_ / time_) : std::abs(m_.final_abs_e);
  r.chattering_hz = r.sim_time > 0 ? static_cast<double>(sign_changes_) / r.sim_time : 0.0;
  return r;
}

}  // namespace hstsim
