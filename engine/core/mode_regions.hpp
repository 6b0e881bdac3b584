#pragma once
// Which mode is active where: the regions Omega_i of (6) for a list of modes started by time
// (`from`) or by position (`at_position`), engine/MODEL.md "Modes". The active mode at (t, x) is
// the last one in the list whose start holds there: a time mode once t >= from, a position mode
// while x >= at_position. A pure function of (t, x), so that a train rolling back over a
// position start is in the region before it again, and a replay finds the same modes.

#include <vector>

#include "engine/core/constants.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim {

class ModeRegions {
 public:
  explicit ModeRegions(const std::vector<ModeSpec>& modes);

  /// The last mode whose start holds at time t [s] and position x [m]; mode 0 when none does
  /// (validate(): the first mode is a time mode from t = 0, so only a position mode's
  /// region can be left behind).
  int active(double t, double x) const;

  /// Whether ramp k of position mode i is still entering at x (x < at_position + ramp).
  bool ramping(int i, int k, double x) const;

  /// The positions [lo, hi) around x within which, at time t, neither the active mode nor its
  /// ramps' state changes: the next position start after the active mode, the active position
  /// mode's own start and ramp ends. Infinite where no position can change anything.
  struct Window {
    double lo = -kInf;  // m
    double hi = kInf;   // m
  };
  Window window(double t, double x) const;

  /// True if any mode starts by position.
  bool any_position() const { return any_position_; }

 private:
  const std::vector<ModeSpec>& modes_;
  bool any_position_ = false;
};

}  // namespace hstsim
