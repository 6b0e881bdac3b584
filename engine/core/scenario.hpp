#pragma once
// The scenario: everything that defines one simulation run, as plain data in SI units.
// The JSON codec (server/codec) maps the file format of INTERFACES.md onto these types; the
// engine never sees JSON. Defaults here are the documented defaults of the file format.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/command.hpp"
#include "engine/core/constants.hpp"
#include "engine/core/error.hpp"
#include "engine/core/fault_spec.hpp"
#include "engine/core/reference_profile.hpp"
#include "engine/core/signal.hpp"

namespace hstsim {

struct TrainSpec {
  double mass = 4.0e5;  // kg, M of (1); a mode may override it
  int motors = 16;      // n of (12)
  double max_motor_force = kInf;  // N, |F_j| limit of a healthy motor (beyond the paper)
  bool operator==(const TrainSpec&) const = default;
};

/// Indices of the parameters that may enter a mode through a ramp indicator Psi of (6).
enum class RampedParam { a = 0, b = 1, c = 2, theta = 3, D = 4 };
inline constexpr int kRampedParams = 5;

/// One piecewise-constant operating mode (9)-(10), active from `from` to the next mode's `from`.
struct ModeSpec {
  double from = 0.0;       // s
  double mass = 0.0;       // kg, 0 = TrainSpec::mass
  double a = 0.0;          // m/s^2, rolling resistance per unit mass
  double b = 0.0;          // 1/s, linear resistance per unit mass
  double c = 0.0;          // 1/m, quadratic resistance per unit mass
  double theta_deg = 0.0;  // deg, slope angle; vartheta = sin(theta)
  double D = 0.0;          // -, degree of curvature; force 0.004 D per unit mass (3)
  /// s, per parameter: length of the ramp chi = (t - from) / ramp in (0, 1] (0 = a 0-1 step).
  std::array<double, kRampedParams> ramp{};
  bool operator==(const ModeSpec&) const = default;
};

/// One piece of the disturbance d(t) of (66); chi_d of (10) is the indicator of [from, to).
struct DisturbanceSpec {
  double from = 0.0;           // s
  double to = kInf;            // s
  std::optional<double> bound; // N, |d| bound known to the controller (lambda0 M); none = unknown
  Signal signal;               // N
  bool operator==(const DisturbanceSpec&) const = default;
};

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

enum class ControllerKind { adaptive, fixed_gain, pid };
enum class SwitchingKind { sign, sat };
/// How the control law meets the integrator (see ClosedLoop's class comment).
enum class SamplingKind { continuous, zoh };

/// Adaptation gains Gamma of (27)-(31), (37)/(61), (41), (44), (54).
struct AdaptationGains {
  double a = 1.0;        // Gamma_a
  double b = 1.5625e-4;  // Gamma_b = 1/80^2
  double c = 2.441e-8;   // Gamma_c = 1/80^4
  double theta = 1.039e-2;  // Gamma_vartheta = 1/g^2
  double D = 62500.0;    // Gamma_D = 1/0.004^2
  double rho = 2.041e4;  // Gamma_m (rho_i law)
  double xi = 8.0e6;     // Gamma_xi
  double rho_knu = 3.125e-7;  // Gamma_knu
  double lambda = 2.0e-3;     // Gamma_d0 of (54)
  bool operator==(const AdaptationGains&) const = default;
};

/// Optional projection of the rho estimates onto intervals (beyond the paper).
struct ProjectionSpec {
  double rho_min = 0.0, rho_max = kInf;          // kg
  double rho_knu_min = 0.0, rho_knu_max = kInf;  // -
  bool operator==(const ProjectionSpec&) const = default;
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
  // What the designer knows (MODEL.md): an upper bound on the mass, how many motors may fail,
  // and the bound delta0 on the unparameterizable failure terms (49).
  double mass_max = 0.0;      // kg, 0 = 1.1 x the largest mode mass
  int max_failed_motors = -1; // -1 = 1 with failure compensation, else 0
  double delta0 = -1.0;       // N, -1 = sum of the faults' unparam_bound
  std::optional<ProjectionSpec> projection;
  double sigma = 0.0;  // 1/s, sigma-modification theta' = law - sigma (theta - theta(0))
  // PID baseline on e = x_m - x: total force kp e + ki int e + kd e'.
  double kp = 4.0e5;  // N/m
  double ki = 4.0e4;  // N/(m s)
  double kd = 8.0e5;  // N s/m
  bool operator==(const ControllerSpec&) const = default;
};

/// Divergence limits: beyond them, or on NaN/inf, the run stops in the diverged state.
struct LimitsSpec {
  double max_abs_e = 1.0e4;  // m
  double max_abs_v = 1.0e3;  // m/s
  bool operator==(const LimitsSpec&) const = default;
};

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  double duration = 2000.0;   // s
  double dt = 1.0e-3;         // s
  double output_every = 0.1;  // s between trace rows
  TrainSpec train;
  ReferenceSpec reference;
  std::vector<ModeSpec> modes;
  std::vector<DisturbanceSpec> disturbance;
  std::vector<FaultSpec> faults;
  UncertaintySpec uncertainty;
  InitialSpec initial;
  ControllerSpec controller;
  std::vector<ScheduledCommand> schedule;
  LimitsSpec limits;
  bool operator==(const Scenario&) const = default;
};

/// All semantic checks of INTERFACES.md that do not depend on the file syntax, every rule the
/// scenario breaks (kind invalid, path of the offending field, "faults[2].motor"); empty = valid.
std::vector<Error> validate(const Scenario& scenario);

/// The resolved designer bounds of ControllerSpec (its 0 / -1 defaults filled in).
struct DesignBounds {
  double mass_max;       // kg
  int max_failed;        // -
  double delta0;         // N
  double rho0;           // 1/kg, lower bound on m k_nu (Theorems 2-5) or on m (Theorem 1)
  double rho0_knu;       // -, lower bound on k_nu
};
DesignBounds design_bounds(const Scenario& scenario);

}  // namespace hstsim

namespace hstsim {

/// The mass [kg] of the mode active at time t.
double mode_mass_at(const Scenario& scenario, double t);

}  // namespace hstsim
