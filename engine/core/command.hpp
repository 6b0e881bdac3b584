#pragma once
// Commands that change a running simulation. They are applied only at step boundaries, by
// Simulation::apply, whether they come live (REST, WebSocket) or from a scenario's schedule:
// one code path, so that a recorded session replays bit for bit.

#include <map>
#include <optional>
#include <string>
#include <variant>

#include "engine/core/error.hpp"
#include "engine/core/fault_spec.hpp"

namespace hstsim {

/// A partial update of the controller settings; unset fields keep their value.
struct GainUpdate {
  std::optional<double> r1, r2;
  std::optional<double> gamma_a, gamma_b, gamma_c, gamma_theta, gamma_D;
  std::optional<double> gamma_rho, gamma_xi, gamma_rho_knu, gamma_lambda;
  std::optional<double> k1, k2, eps, sigma, delta0;
  std::optional<double> kp, ki, kd;
  std::optional<std::string> switching;  // "sign" | "sat"
  /// Declared parameters of plugin laws, by flat name "plugin.LAW.PARAM" (plugin_gain_name()).
  std::map<std::string, double> plugin;
  bool operator==(const GainUpdate&) const = default;
};

/// Inject a fault; `fault.from` is when it starts (at or after the current time). The
/// simulation assigns the id.
struct InjectFault {
  FaultSpec fault;
  bool operator==(const InjectFault&) const = default;
};

/// End fault `id` now (a pending fault is cancelled).
struct RepairFault {
  int id = 0;
  bool operator==(const RepairFault&) const = default;
};

using Command = std::variant<InjectFault, RepairFault, GainUpdate>;

/// A command the scenario applies at simulated time `at` (s).
struct ScheduledCommand {
  double at = 0.0;
  Command command;
  bool operator==(const ScheduledCommand&) const = default;
};

}  // namespace hstsim
