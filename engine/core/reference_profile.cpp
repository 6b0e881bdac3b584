#include "engine/core/reference_profile.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace hstsim {

ReferenceProfile::ReferenceProfile(const ReferenceSpec& spec) {
  const double lowest = -std::numeric_limits<double>::infinity();
  const double v_start = spec.transitions.empty() ? 0.0 : spec.transitions.front().v0;
  // The first cruise piece extends to -inf so that lookups never fall off the front; x_start
  // is referred to t = 0 where x_m(0) = x0.
  pieces_.push_back({lowest, spec.x0, v_start, 0.0, 0.0});
  double t = 0.0;
  double x = spec.x0;
  double v = v_start;
  for (const ReferenceTransition& tr : spec.transitions) {
    assert(tr.t1 > tr.t0);
    x += v * (tr.t0 - t);  // cruise up to t0
    const double duration = tr.t1 - tr.t0;
    pieces_.push_back({tr.t0, x, tr.v0, tr.v1 - tr.v0, duration});
    // Distance covered by the transition: v0 T + dv T (1/2 + (cos 2 pi - 1) / (4 pi^2)).
    x += tr.v0 * duration + (tr.v1 - tr.v0) * duration * 0.5;
    t = tr.t1;
    v = tr.v1;
    pieces_.push_back({t, x, v, 0.0, 0.0});
  }
}

const ReferenceProfile::Piece& ReferenceProfile::piece_at(double t) const {
  // Last piece with t_start <= t.
  auto it = std::upper_bound(pieces_.begin() + 1, pieces_.end(), t,
                             [](double value, const Piece& p) { return value < p.t_start; });
  return *(it - 1);
}

std::vector<double> ReferenceProfile::breakpoints() const {
  std::vector<double> out;
  for (std::size_t i = 1; i < pieces_.size(); ++i) out.push_back(pieces_[i].t_start);
  return out;
}

}  // namespace hstsim
