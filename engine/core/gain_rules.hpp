#pragma once
// The ranges of the controller settings, in one table shared by scenario validation and live
// gain updates, so that a value a file may not hold cannot be set over REST either.

#include <optional>
#include <vector>

#include "engine/core/command.hpp"

namespace hstsim {

struct ControllerSpec;
enum class ControllerKind;

/// Range errors of a controller spec; fields are relative to "controller" ("gains.rho").
std::vector<Error> check_controller(const ControllerSpec& c, int motors);

/// Applies a partial update atomically: on error (kind invalid, path = the update's name,
/// "gamma_rho"), `c` is left unchanged. A plugin law's parameter ("plugin.pid.kp") must be one
/// its law declares, within the declared range; it lands in c.plugin.params (the law's
/// set_param is the simulation's to call).
std::optional<Error> apply_gains(ControllerSpec& c, const GainUpdate& update);

/// The part of `update` that controller `c` reads: the PID baseline only kp, ki and kd; the
/// fixed-gain law the backstepping settings (r1, r2, k1, k2, eps, delta0, switching); the
/// adaptive law everything but the PID's three; a plugin law the parameters it declares.
/// nullopt when it reads none of them. A compared run in `hstsim serve` takes only its part of
/// a live gain update.
std::optional<GainUpdate> gains_used_by(const ControllerSpec& c, const GainUpdate& update);

/// What a setting left unset means: it never is; it scales with the train (scaled_gains(); a
/// scenario file writes null); it is derived from the scenario (design_bounds(); left out).
enum class GainUnset { never, scales_with_train, derived };

/// One controller setting that a live gain update may change, and what a display, a schema
/// or a document needs to know of it.
struct GainInfo {
  const char* name;         // flat name in REST, WebSocket and schedule bodies: "gamma_rho"
  const char* path;         // where a scenario file holds it, under "controller": "gains.rho"
  const char* symbol;       // as the paper writes it (UTF-8), for displays: "Γ_ρ"
  const char* unit;         // SI; "" for a pure number
  const char* description;  // one line, for tooltips and documents
  bool strictly_positive;   // its range: > 0, else >= 0
  std::optional<double> GainUpdate::*update;  // its field in a GainUpdate
  GainUnset unset = GainUnset::never;
};

/// The one table of the gains, in display order. Scenario validation, live updates, the codec's
/// gain bodies (REST, WebSocket, schedule), GET /api/gains and /api/gains/schema, the OpenAPI
/// document (generated from it at build time) and the dashboard's gain panel (which reads it
/// from the server) all go through it.
const std::vector<GainInfo>& gain_table();

/// The table's names, in its order.
const std::vector<const char*>& gain_names();

/// Sets a gain by its flat name; nullopt unsets one that may be unset (GainUnset). No range
/// check: that is validation's (check_controller) or apply_gains'.
void set_gain_value(ControllerSpec& c, const char* name, std::optional<double> value);

/// Reads a gain by its flat name (switching excluded); nullopt for an unknown name or a setting
/// left unset (read an effective_controller() for the values a run uses).
std::optional<double> gain_value(const ControllerSpec& c, const char* name);

}  // namespace hstsim
