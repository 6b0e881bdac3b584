#pragma once
// The actuator failure model (11)-(17) of one motor, plus two kinds beyond the paper.

#include <algorithm>
#include <optional>

#include "engine/core/constants.hpp"
#include "engine/core/enum_table.hpp"
#include "engine/core/signal.hpp"

namespace hstsim {

/// An actuator failure of motor `motor` on [from, to): (11) parametric force, (16) plus an
/// unparameterizable bounded term, or (beyond the paper) loss of effectiveness / lock-in-place.
/// Total failure is force 0; a stuck motor is a constant force.
struct FaultSpec {
  enum class Kind { force, effectiveness, lock_in_place };
  int id = 0;        // assigned by the simulation, unique per run
  int motor = 1;     // 1..n
  double from = 0.0; // s
  double to = kInf;  // s
  Kind kind = Kind::force;
  Signal force = constant_signal(0.0);  // N, Fbar_j0 + sum Fbar_jk f_k(t) (kind force; 0 = total failure)
  double effectiveness = 1.0;           // -, fraction of the command delivered (kind effectiveness)
  Signal unparam;                       // N, deltabar_j(t) of (16)
  std::optional<double> unparam_bound;  // N, |deltabar_j| <= it; unset: unparam.bound()
  bool operator==(const FaultSpec&) const = default;

  bool active_at(double t) const { return from <= t && t < to; }
  /// The bound on |deltabar_j| the designer is told (N).
  double unparam_limit() const { return unparam_bound.value_or(unparam.bound()); }
};

/// The one spelling of a fault's kind in every output (REST, events, the file format's key).
inline constexpr EnumNames<FaultSpec::Kind, 3> kFaultKinds{
    "fault kind",
    {"force", "effectiveness", "lock_in_place"},
    {FaultSpec::Kind::force, FaultSpec::Kind::effectiveness, FaultSpec::Kind::lock_in_place}};
inline const char* fault_kind_name(FaultSpec::Kind k) { return kFaultKinds.name_of(k); }

/// How a run numbers its faults, in the order they are defined or injected: an explicit id is
/// kept (a replayed session keeps the ids the live one gave out), 0 takes the next after the
/// largest so far. One rule for the simulation and for the scenario's validation.
inline int take_fault_id(int requested, int& next) {
  if (requested == 0) return next++;
  next = std::max(next, requested + 1);
  return requested;
}

}  // namespace hstsim
