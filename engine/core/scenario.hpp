#pragma once
// The scenario: everything that defines one simulation run, as plain data in SI units. It is the
// model: a Simulation never changes it (what evolves is the run's data, see simulation.hpp).
// The JSON codec (server/codec) maps the file format of server/INTERFACES.md onto these types;
// the engine never sees JSON. The defaults are here and only here: a default-constructed
// Scenario is the JSON object {}, and every field the file leaves out keeps the value below.
// Settings that scale with other fields (gains with the train, the designer's bounds with the
// modes and faults) are std::optional: unset means "derived", resolved when a run starts
// (effective_controller(), design_bounds()).

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/command.hpp"
#include "engine/core/constants.hpp"
#include "engine/core/effort_curve.hpp"
#include "engine/core/error.hpp"
#include "engine/core/fault_spec.hpp"
#include "engine/core/line_spec.hpp"
#include "engine/core/mode_spec.hpp"
#include "engine/core/reference_profile.hpp"
#include "engine/core/signal.hpp"

struct hstsim_controller;  // engine/plugin/hstsim_controller.h

namespace hstsim {

struct TrainSpec {
  double mass = 4.0e5;  // kg, M of (1); a mode may override it
  int motors = 16;      // n of (12)
  double max_motor_force = kInf;  // N, |F_j| limit of a healthy motor (beyond the paper)
  /// Per-motor tractive-effort and braking-effort curves (beyond the paper; default: none). A
  /// motor that follows the command delivers it clipped to them at the current speed.
  EffortCurve traction;
  EffortCurve braking;
  double length = 400.0;  // m, head to tail: a line's ramps and its speed limits' tail rule
  /// What reaches the wheel of what the train draws from the line while motoring, and what
  /// reaches the line of what the motors take at the wheel while braking (0 = no regeneration).
  /// Only the energy metrics read them (engine/MODEL.md, "Energy, comfort and stops").
  double traction_efficiency = 0.85;  // -, in (0, 1]
  double regen_efficiency = 0.7;      // -, in [0, 1]
  bool operator==(const TrainSpec&) const = default;
};

/// One piece of the disturbance d(t) of (66); chi_d of (10) is the indicator of [from, to).
struct DisturbanceSpec {
  double from = 0.0;           // s
  double to = kInf;            // s
  std::optional<double> bound; // N, |d| bound known to the controller (lambda0 M); none = unknown
  Signal signal;               // N
  bool operator==(const DisturbanceSpec&) const = default;
};

/// The mass [kg] of a mode: its own, or the train's when it leaves it at 0.
inline double mode_mass(const ModeSpec& mode, const TrainSpec& train) { return mode.mass > 0 ? mode.mass : train.mass; }

/// The unparameterizable system variations Delta b(t), Delta c(t) of (59).
struct UncertaintySpec {
  Signal delta_b;  // 1/s
  Signal delta_c;  // 1/m
  bool operator==(const UncertaintySpec&) const = default;
};

struct InitialSpec {
  double x = 0.0;               // m, x1(0)
  double v = 0.0;               // m/s, x2(0)
  double estimate_ratio = 0.9;  // -, every estimate starts at this fraction of its true value
  bool operator==(const InitialSpec&) const = default;
};

enum class ControllerKind { adaptive, fixed_gain, pid, plugin };
/// The kinds whose law is the backstepping law of Theorems 1-5, with its estimates in the state.
inline bool backstepping(ControllerKind k) { return k == ControllerKind::adaptive || k == ControllerKind::fixed_gain; }
enum class SwitchingKind { sign, sat };
/// How the control law meets the integrator (see ClosedLoop's class comment).
enum class SamplingKind { continuous, zoh };
/// What the adaptive laws do while the motors are at their effort curves (engine/MODEL.md,
/// "Traction and braking limits"): `none` integrates them as the theorems state; `freeze` stops
/// every estimate whose update would push the command further beyond the curve (conditional
/// integration).
enum class AntiWindupKind { none, freeze };

/// Adaptation gains Gamma of (27)-(31), (37)/(61), (41), (44), (54). Each loop is normalised by
/// the size of its regressor (speed scale 80 m/s; engine/MODEL.md, "Preset settings"); the three
/// that scale with the train are unset by default and resolved by effective_controller().
struct AdaptationGains {
  double a = 1.0;        // Gamma_a
  double b = 1.5625e-4;  // Gamma_b = 1/80^2
  double c = 2.441e-8;   // Gamma_c = 1/80^4
  double theta = 1.039e-2;  // Gamma_vartheta = 1/g^2
  double D = 62500.0;    // Gamma_D = 1/kCurvature^2
  std::optional<double> rho;      // Gamma_m (rho_i law); unset: 0.1 M_u / 0.35^2 (scaled_gains)
  std::optional<double> xi;       // Gamma_xi; unset: 20 M
  std::optional<double> rho_knu;  // Gamma_knu; unset: 0.5 M / (n (2e5 N)^2)
  double lambda = 2.0e-3;         // Gamma_d0 of (54)
  bool operator==(const AdaptationGains&) const = default;
};

/// Optional projection of the rho estimates onto intervals (beyond the paper).
struct ProjectionSpec {
  double rho_min = 0.0, rho_max = kInf;          // kg
  double rho_knu_min = 0.0, rho_knu_max = kInf;  // -
  bool operator==(const ProjectionSpec&) const = default;
};

/// A user control law in a C library (engine/plugin/hstsim_controller.h). The engine never opens
/// the file: a loader outside it (engine/plugin/plugin_library.hpp) sets `law`, and validate()
/// then checks what the loaded law declares. Two specs are equal when they name the same law
/// with the same configuration and parameters, loaded or not.
struct PluginSpec {
  std::string library;          // the file, as named (a relative one from the current directory)
  std::string name;             // or a law of hstsim serve --controllers, by its declared name
  std::string config = "{}";    // JSON text, handed to the law's create() unread
  /// Values of declared parameters (by their declared names), set with set_param() after
  /// create(); one absent has the value create() gave it (its declared default).
  std::map<std::string, double> params;
  std::shared_ptr<const hstsim_controller> law;  // the loaded descriptor; keeps its library open
  bool operator==(const PluginSpec& o) const {
    return library == o.library && name == o.name && config == o.config && params == o.params;
  }
};

struct ControllerSpec {
  ControllerKind kind = ControllerKind::adaptive;
  double r1 = 1.0;  // 1/s, (21)
  double r2 = 2.0;  // 1/s, (34)
  AdaptationGains gains;
  std::vector<Signal> basis;          // f_k(t) of (15); varpi = [1, f_1, ...]
  bool failure_compensation = false;  // Theorems 2-5 (else Theorem 1: the output is the total force)
  bool unknown_disturbance_bounds = false;  // Theorem 4: lambda estimated by (54)
  bool nonlinear_damping = false;           // Theorem 5: nu_Delta of (62)
  double k1 = 1.5625e-3;  // s/m^2... gain of -k1 z2 x2^2 in (62)
  double k2 = 1.2207e-6;  // gain of -k2 z2 x2^4 in (62)
  SwitchingKind switching = SwitchingKind::sign;
  double eps = 1.0e-3;  // m/s, boundary layer of sat(z2 / eps)
  bool paper_signs = false;  // the printed signs of (44), (54), (61), for study only
  SamplingKind sampling = SamplingKind::continuous;
  // What the designer knows (engine/MODEL.md, "Preset settings"): an upper bound on the mass, how
  // many motors may fail, and the bound delta0 on the unparameterizable failure terms (49).
  // Unset: resolved by design_bounds().
  std::optional<double> mass_max;       // kg; unset: 1.1 x the largest mode mass
  std::optional<int> max_failed_motors; // unset: 1 with failure compensation, else 0
  std::optional<double> delta0;         // N; unset: per motor the largest unparam bound, summed
  std::optional<ProjectionSpec> projection;
  double sigma = 0.0;  // 1/s, sigma-modification theta' = law - sigma (theta - theta(0))
  AntiWindupKind anti_windup = AntiWindupKind::none;
  // PID baseline on e = x_m - x: total force kp e + ki int e + kd e'.
  double kp = 4.0e5;  // N/m
  double ki = 4.0e4;  // N/(m s)
  double kd = 8.0e5;  // N s/m
  PluginSpec plugin;  // kind plugin
  /// s, the period of a discrete plugin law (a whole multiple of dt); unset: dt.
  std::optional<double> period;
  bool operator==(const ControllerSpec&) const = default;
};

/// At most this many basis signals f_k(t) of (15) (check_controller).
inline constexpr int kMaxBasisSignals = 6;
/// At most this many coefficients xi of (41): the constant and one per basis signal.
inline constexpr int kMaxXi = kMaxBasisSignals + 1;
/// At most this many disturbance pieces may be active at one time (validate()): each carries a
/// bound estimate in the integrator's state under Theorem 4.
inline constexpr int kMaxActiveDisturbances = 8;

/// The number of failure-compensation coefficients xi of (41) a controller estimates: one for
/// the constant and one per basis signal f_k, none without failure compensation.
inline int xi_size(const ControllerSpec& c) { return c.failure_compensation ? static_cast<int>(c.basis.size()) + 1 : 0; }

/// Divergence limits: beyond them, or on NaN/inf, the run stops in the diverged state; and the
/// passenger-comfort limit the ride metrics count time above (it stops nothing).
struct LimitsSpec {
  double max_abs_e = 1.0e4;  // m
  double max_abs_v = 1.0e3;  // m/s
  double comfort_jerk = 1.0;  // m/s^3, > 0
  bool operator==(const LimitsSpec&) const = default;
};

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  double duration = 2000.0;   // s
  double dt = 1.0e-3;         // s
  double output_every = 0.1;  // s between trace rows
  TrainSpec train;
  ReferenceSpec reference = paper_reference();
  std::vector<ModeSpec> modes = {paper_mode()};
  std::vector<DisturbanceSpec> disturbance;
  std::vector<FaultSpec> faults;
  UncertaintySpec uncertainty;
  InitialSpec initial;
  ControllerSpec controller;
  std::vector<ScheduledCommand> schedule;
  LimitsSpec limits;
  /// The line the train runs on (engine/MODEL.md, "Lines"); when set, `modes` and `reference` are
  /// what expand_line() made of it (apply_line(), engine/core/line.hpp). The paper presets have none.
  std::optional<LineSpec> line;
  bool operator==(const Scenario&) const = default;
};

/// The keys a fault's start and end have where it is written: "from"/"to" in a scenario's
/// faults, "at"/"until" in a command.
struct FaultKeys {
  const char* from;
  const char* to;
};

/// The rules one fault meets by itself, whether the scenario defines it, the schedule or a live
/// command injects it: a motor in 1..motors, a start that is a time >= 0, an end after it,
/// effectiveness within [0, 1], finite signals, a bound >= 0, an id >= 1 or 0 (assigned). Paths
/// are relative to the fault; all of kind invalid. What depends on the run (a start in the past,
/// another fault on the motor, an id in use) is checked where the run is known.
std::vector<Error> check_fault(const FaultSpec& fault, int motors, FaultKeys keys);

/// All semantic checks of server/INTERFACES.md that do not depend on the file syntax, every rule the
/// scenario breaks (kind invalid, path of the offending field, "faults[2].motor"); empty = valid.
std::vector<Error> validate(const Scenario& scenario);

/// The gains that scale with the train, for `controller` on `train`: Gamma_m = 0.1 M_u / 0.35^2
/// with M_u the mass per unit of command (M / n for the per-motor laws of Theorems 2-5, M for
/// Theorem 1's total force), Gamma_xi = 20 M, Gamma_knu = 0.5 M / (n (2e5 N)^2).
AdaptationGains scaled_gains(const ControllerSpec& controller, const TrainSpec& train);

/// The controller as a run uses it: `scenario.controller` with every unset gain resolved
/// (scaled_gains()); the designer's bounds stay for design_bounds().
ControllerSpec effective_controller(const Scenario& scenario);

/// The resolved designer bounds of ControllerSpec (its unset fields filled in).
struct DesignBounds {
  double mass_max = 0.0;  // kg
  int max_failed = 0;     // -
  double delta0 = 0.0;    // N
  double rho0 = 0.0;      // 1/kg, lower bound on m k_nu (Theorems 2-5) or on m (Theorem 1)
  double rho0_knu = 0.0;  // -, lower bound on k_nu
};
/// For `controller` (the scenario's, or as gain commands left it) on the scenario's train,
/// modes and faults: the designer knows the faults the scenario defines, not those injected
/// later.
DesignBounds design_bounds(const Scenario& scenario, const ControllerSpec& controller);
inline DesignBounds design_bounds(const Scenario& scenario) { return design_bounds(scenario, scenario.controller); }

/// The mass [kg] of the last time mode started by time t (position modes are reached when the
/// run gets there, which a scenario alone does not tell).
double mode_mass_at(const Scenario& scenario, double t);

}  // namespace hstsim
