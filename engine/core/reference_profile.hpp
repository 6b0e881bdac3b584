#pragma once
// The distance-to-go curve x_m(t) the train tracks (the paper's Fig. 1; engine/MODEL.md,
// "Presets"): cruise at
// constant speed between transitions; in a transition [t0, t1] the speed moves from v0 to v1
// with a raised-cosine acceleration
//     v = v0 + (v1 - v0) (tau - sin(2 pi tau) / (2 pi)),   tau = (t - t0) / (t1 - t0),
// so that x_m, x_m' and x_m'' are continuous and known in closed form.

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
  static ReferencePoint eval(const Piece& piece, double t);
  /// A transition piece with sin(2 pi tau) and cos(2 pi tau) given (by a SineBank).
  static ReferencePoint eval_transition(const Piece& piece, double t, double sin2pitau, double cos2pitau);

  /// Times where x_m''' jumps: every transition's t0 and t1.
  std::vector<double> breakpoints() const;

 private:
  std::vector<Piece> pieces_;
};

}  // namespace hstsim
