#pragma once
// The sinusoids of one segment (disturbances, failure forces, basis signals, the reference's
// raised cosine), advanced along the step sequence by rotation instead of one sin() per stage.
//
// A step from t to t + h needs every sinusoid at t + h/2 and t + h. From exact values at a base
// time, rotating by omega h/2 and omega h costs four flops per sinusoid; the base then moves to
// t + h. The values must be a function of the step sequence alone, not of when the simulation
// happened to rebuild its segment (a live command rebuilds it where a replay does not), so:
// a sinusoid enters with exact values, keeps its rotated state across rebuilds, and every
// sinusoid is re-synchronised exactly on the global grid points k dt with k % kResyncSteps == 0.
// The rotation error stays below 1e-14.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace hstsim {

class SineBank {
 public:
  static constexpr int kResyncSteps = 64;

  /// `dt`: the nominal step (s) that full steps are rotated by.
  void set_nominal_step(double dt) {
    dt_ = dt;
    h_rot_ = -1.0;
  }

  /// Starts a new entry list at time t; entries re-added by add() keep their state.
  void begin(double t) {
    old_omega_.swap(omega_);
    old_phase_.swap(phase_);
    old_s_.swap(s_);
    old_c_.swap(c_);
    old_valid_ = t == t_base_;
    omega_.clear();
    phase_.clear();
    s_.clear();
    c_.clear();
    t_base_ = t;
    h_rot_ = -1.0;
  }
  /// Index of sin(omega t + phase), shared with an identical earlier entry.
  int add(double omega, double phase) {
    for (std::size_t i = 0; i < omega_.size(); ++i)
      if (omega_[i] == omega && phase_[i] == phase) return static_cast<int>(i);
    omega_.push_back(omega);
    phase_.push_back(phase);
    double s = 0.0, c = 0.0;
    bool carried = false;
    for (std::size_t i = 0; old_valid_ && i < old_omega_.size(); ++i)
      if (old_omega_[i] == omega && old_phase_[i] == phase) {
        s = old_s_[i];
        c = old_c_[i];
        carried = true;
        break;
      }
    if (!carried) {
      s = std::sin(omega * t_base_ + phase);
      c = std::cos(omega * t_base_ + phase);
    }
    s_.push_back(s);
    c_.push_back(c);
    return static_cast<int>(omega_.size()) - 1;
  }
  int size() const { return static_cast<int>(omega_.size()); }

  /// Writes the values at base + h/2 and base + h (into s_half/c_half and s_end/c_end, each of
  /// size()), then moves the base to `t_end` = base + h. `resync`: t_end is a re-sync point.
  void advance(double t_end, bool resync, double* s_half, double* c_half, double* s_end, double* c_end) {
    const double h = t_end - t_base_;
    const std::size_t n = omega_.size();
    if (resync) {
      exact_at(t_base_ + 0.5 * h, s_half, c_half);
      exact_at(t_end, s_end, c_end);
      for (std::size_t i = 0; i < n; ++i) {
        s_[i] = s_end[i];
        c_[i] = c_end[i];
      }
      t_base_ = t_end;
      return;
    }
    // t = k dt makes h vary in its last bits from step to step, by up to a few ulp of t, which
    // outgrows 1e-9 dt beyond t of about 8,000 s at dt = 1 ms: such steps rotate by the nominal
    // dt (a phase error of omega times that rounding, far below the re-sync cadence), other steps
    // by their own h. Either way the constants are a function of h alone, whatever the history.
    const double h_use = std::abs(h - dt_) <= 1e-9 * dt_ + 4.0 * std::numeric_limits<double>::epsilon() * std::abs(t_end) ? dt_ : h;
    if (h_use != h_rot_) {
      rot_s_half_.resize(n);
      rot_c_half_.resize(n);
      rot_s_.resize(n);
      rot_c_.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        rot_s_half_[i] = std::sin(0.5 * omega_[i] * h_use);
        rot_c_half_[i] = std::cos(0.5 * omega_[i] * h_use);
        rot_s_[i] = std::sin(omega_[i] * h_use);
        rot_c_[i] = std::cos(omega_[i] * h_use);
      }
      h_rot_ = h_use;
      ++rotations_computed_;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double s = s_[i], c = c_[i];
      s_half[i] = s * rot_c_half_[i] + c * rot_s_half_[i];
      c_half[i] = c * rot_c_half_[i] - s * rot_s_half_[i];
      s_end[i] = s * rot_c_[i] + c * rot_s_[i];
      c_end[i] = c * rot_c_[i] - s * rot_s_[i];
      s_[i] = s_end[i];
      c_[i] = c_end[i];
    }
    t_base_ = t_end;
  }

  /// The base state, kept so that a step can be repeated with another end time (a position
  /// crossing located inside the step: Simulation::step_watching_position).
  struct Mark {
    std::vector<double> s, c;
    double t = 0.0;
  };
  void save(Mark& m) const {
    m.s.assign(s_.begin(), s_.end());
    m.c.assign(c_.begin(), c_.end());
    m.t = t_base_;
  }
  void restore(const Mark& m) {
    std::copy(m.s.begin(), m.s.end(), s_.begin());
    std::copy(m.c.begin(), m.c.end(), c_.begin());
    t_base_ = m.t;
  }

  double base_time() const { return t_base_; }
  /// How often advance() has computed its rotation constants (four sin/cos per sinusoid): once
  /// per distinct step length, so a run on the dt grid computes them once (sine_bank_test).
  long rotations_computed() const { return rotations_computed_; }
  /// The values at base_time(): what the last step ended with (or exact for new entries).
  const double* base_sin() const { return s_.data(); }
  const double* base_cos() const { return c_.data(); }

  void exact_at(double t, double* s, double* c) const {
    for (std::size_t i = 0; i < omega_.size(); ++i) {
      const double arg = omega_[i] * t + phase_[i];
      s[i] = std::sin(arg);
      c[i] = std::cos(arg);
    }
  }

 private:
  std::vector<double> omega_, phase_;
  std::vector<double> s_, c_;  // at t_base_
  std::vector<double> old_omega_, old_phase_, old_s_, old_c_;
  bool old_valid_ = false;
  std::vector<double> rot_s_half_, rot_c_half_, rot_s_, rot_c_;
  double t_base_ = 0.0;
  double dt_ = 0.0;
  double h_rot_ = -1.0;
  long rotations_computed_ = 0;
};

}  // namespace hstsim
