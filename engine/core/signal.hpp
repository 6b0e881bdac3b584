#pragma once
// Known time signals of the scenario format: disturbances d(t), failure forces (11)/(16),
// basis signals f_k(t) of (15), and the unparameterizable variations Delta b, Delta c of (59).

#include <cmath>
#include <vector>

namespace hstsim {

/// exp(-x) for x >= 0, without libm's slow underflow path (and errno) once it is 0 anyway.
inline double exp_decay(double x) { return x > 745.0 ? 0.0 : std::exp(-x); }

/// One summand of a Signal. Units are those of the signal it belongs to (N for forces,
/// 1/s for Delta b, ...).
struct SignalTerm {
  enum class Kind { constant, sine, exp_rise };
  Kind kind = Kind::constant;
  double amp = 0.0;    // value (constant) or amplitude (sine, exp_rise)
  double omega = 0.0;  // rad/s, sine only
  double phase = 0.0;  // rad, sine only
  double rate = 0.0;   // 1/s, exp_rise only

  static SignalTerm constant(double v) { return {Kind::constant, v, 0, 0, 0}; }
  static SignalTerm sine(double amp, double omega, double phase = 0.0) {
    return {Kind::sine, amp, omega, phase, 0};
  }
  static SignalTerm exp_rise(double amp, double rate) { return {Kind::exp_rise, amp, 0, 0, rate}; }

  bool operator==(const SignalTerm&) const = default;
};

/// A sum of terms: const v; amp sin(omega t + phase) with t absolute;
/// amp (1 - exp(-rate (t - from))) measured from the start `from` of the interval it belongs to.
struct Signal {
  std::vector<SignalTerm> terms;

  double operator()(double t, double from) const {
    double s = 0.0;
    for (const SignalTerm& term : terms) {
      switch (term.kind) {
        case SignalTerm::Kind::constant: s += term.amp; break;
        case SignalTerm::Kind::sine: s += term.amp * std::sin(term.omega * t + term.phase); break;
        case SignalTerm::Kind::exp_rise: s += term.amp * (1.0 - exp_decay(term.rate * (t - from))); break;
      }
    }
    return s;
  }

  /// A bound on |s(t)| for t >= from: the sum of |amp|. Exact for the paper's signals.
  double bound() const {
    double b = 0.0;
    for (const SignalTerm& term : terms) b += std::abs(term.amp);
    return b;
  }

  bool empty() const { return terms.empty(); }
  bool operator==(const Signal&) const = default;
};

inline Signal constant_signal(double v) { return Signal{{SignalTerm::constant(v)}}; }

}  // namespace hstsim
