#pragma once
// The distance-to-go curve x_m(t) the train tracks (the paper's Fig. 1; engine/MODEL.md,
// "Presets"): cruise at
// constant speed between transitions; in a transition [t0, t1] the speed moves from v0 to v1
// with a raised-cosine acceleration
//     v = v0 + (v1 - v0) (tau - sin(2 pi tau) / (2 pi)),   tau = (t - t0) / (t1 - t0),
// so that x_m, x_m' and x_m'' are continuous and known in closed form.

#include <cmath>
#include <numbers>
#include <vector>

namespace hstsim {

struct ReferenceTransition {
  double t0 = 0.0;  // s, start
  double t1 = 0.0;  // s, end (> t0)
  double v0 = 0.0;  // m/s, speed at t0 (equal to the cruise speed before)
  double v1 = 0.0;  // m/s, speed at t1
  bool operator==(const ReferenceTransition&) const = default;
};

struct ReferenceSpec {
  double x0 = 0.0;  // m, x_m(0)
  std::vector<ReferenceTransition> transitions;  // sorted, non-overlapping
  bool operator==(const ReferenceSpec&) const = default;
};

/// The paper's speed profile of Section VIII (Fig. 1), the default reference: 0 -> 50 m/s on
/// [0, 300] s, 50 -> 80 on [500, 700], 80 -> 50 on [1300, 1500], 50 -> 0 on [1700, 2000].
inline ReferenceSpec paper_reference() {
  return {0.0, {{0, 300, 0, 50}, {500, 700, 50, 80}, {1300, 1500, 80, 50}, {1700, 2000, 50, 0}}};
}

/// x_m [m], x_m' [m/s], x_m'' [m/s^2] at one time.
struct ReferencePoint {
  double x = 0.0;
  double v = 0.0;
  double a = 0.0;
};

/// Closed-form evaluation of ReferenceSpec. Pieces are precomputed so that one evaluation is a
/// handful of flops (one sin/cos pair inside a transition).
class ReferenceProfile {
 public:
  /// One cruise or transition interval [t_start, next piece's t_start).
  struct Piece {
    double t_start = 0.0;  // s
    double x_start = 0.0;  // m, x_m(t_start)
    double v0 = 0.0;       // m/s, speed at t_start
    double dv = 0.0;       // m/s, speed change over the piece (0 for a cruise)
    double duration = 0.0; // s, transition length (0 for a cruise)
  };

  explicit ReferenceProfile(const ReferenceSpec& spec);

  ReferencePoint at(double t) const { return eval(piece_at(t), t); }
  const Piece& piece_at(double t) const;
  /// Inline, as eval_transition: for a cruise piece this is two flops, and the right-hand side
  /// calls it twice per step.
  static ReferencePoint eval(const Piece& p, double t) {
    if (p.duration == 0.0) {
      const double t_ref = std::isinf(p.t_start) ? 0.0 : p.t_start;
      return {p.x_start + p.v0 * (t - t_ref), p.v0, 0.0};
    }
    const double phase = kTwoPi * (t - p.t_start) / p.duration;
    return eval_transition(p, t, std::sin(phase), std::cos(phase));
  }
  /// A transition piece with sin(2 pi tau) and cos(2 pi tau) given (by a SineBank). Inline: the
  /// right-hand side evaluates it twice per step, and a call there cost more than its flops.
  static ReferencePoint eval_transition(const Piece& p, double t, double sn, double cs) {
    const double s = t - p.t_start;
    const double tau = s / p.duration;
    ReferencePoint r;
    r.v = p.v0 + p.dv * (tau - sn / kTwoPi);
    r.a = p.dv / p.duration * (1.0 - cs);
    r.x = p.x_start + p.v0 * s + p.dv * p.duration * (0.5 * tau * tau + (cs - 1.0) / (kTwoPi * kTwoPi));
    return r;
  }

  /// Times where x_m''' jumps: every transition's t0 and t1.
  std::vector<double> breakpoints() const;

 private:
  static constexpr double kTwoPi = 2.0 * std::numbers::pi;
  std::vector<Piece> pieces_;
};

}  // namespace hstsim
