#pragma once
// A motor's tractive-effort or braking-effort curve: the largest force magnitude it delivers at a
// speed (beyond the paper; engine/MODEL.md, "Traction and braking limits"). Two forms, as railway
// engineers give them:
//   - parameters: a constant force up to the base speed v_b = power / max_force, then constant
//     power: F(v) = min(max_force, power / |v|);
//   - a table of (speed, force) points from v = 0, interpolated linearly, holding the last
//     point's force beyond it.

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/core/constants.hpp"

namespace hstsim {

struct EffortPoint {
  double v = 0.0;      // m/s, >= 0
  double force = 0.0;  // N, the force magnitude at that speed, >= 0
  bool operator==(const EffortPoint&) const = default;
};

struct EffortCurve {
  double max_force = kInf;  // N, the constant-force part (inf: none)
  double power = kInf;      // W, the constant-power part above the base speed (inf: none)
  /// Replaces max_force and power when not empty: v strictly increasing from 0 (validate()).
  std::vector<EffortPoint> table;
  bool operator==(const EffortCurve&) const = default;

  /// False for the default: no limit at any speed.
  bool limited() const { return !table.empty() || std::isfinite(max_force) || std::isfinite(power); }

  /// N, the largest force magnitude at speed v (m/s, its sign ignored).
  double at(double v) const {
    const double s = std::abs(v);
    if (table.empty()) return s * max_force > power ? power / s : max_force;
    // The first point with a speed above s; tables are short and s moves little between calls.
    const auto it = std::upper_bound(table.begin(), table.end(), s, [](double x, const EffortPoint& p) { return x < p.v; });
    if (it == table.end()) return table.back().force;
    const EffortPoint& hi = *it;
    const EffortPoint& lo = *(it - 1);  // table[0].v == 0 <= s, so it != begin()
    return lo.force + (hi.force - lo.force) * ((s - lo.v) / (hi.v - lo.v));
  }
};

/// Both directions of one motor: traction (positive force) and braking (negative force), each
/// also capped by the constant TrainSpec::max_motor_force.
class MotorEnvelope {
 public:
  MotorEnvelope() = default;
  MotorEnvelope(const EffortCurve& traction, const EffortCurve& braking, double max_motor_force)
      : traction_(traction), braking_(braking), cap_(max_motor_force) {
    curves_ = traction_.limited() || braking_.limited();
  }
  /// False when nothing limits a motor (the paper's case).
  bool limited() const { return curves_ || std::isfinite(cap_); }
  /// N, the largest traction force at speed v (m/s).
  double traction(double v) const { return traction_.limited() ? std::min(cap_, traction_.at(v)) : cap_; }
  /// N, the largest braking force magnitude at speed v (m/s).
  double braking(double v) const { return braking_.limited() ? std::min(cap_, braking_.at(v)) : cap_; }
  /// A command nu (N) as the motor delivers it at speed v: within [-braking(v), traction(v)].
  double clamp(double nu, double v) const {
    if (!curves_) return std::clamp(nu, -cap_, cap_);
    if (nu > 0) return std::min(nu, traction(v));
    return std::max(nu, -braking(v));
  }
  /// +1 when nu is above the traction curve at v, -1 below the braking curve, else 0.
  int saturation(double nu, double v) const {
    if (nu > 0) return nu > traction(v) ? 1 : 0;
    return nu < -braking(v) ? -1 : 0;
  }

 private:
  EffortCurve traction_, braking_;
  double cap_ = kInf;
  bool curves_ = false;
};

}  // namespace hstsim
