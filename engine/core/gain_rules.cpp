#include "engine/core/gain_rules.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "engine/core/scenario.hpp"

namespace hstsim {

namespace {

/// One scalar setting: its flat REST name, its path inside the scenario's controller object,
/// where it lives in ControllerSpec and GainUpdate, and its lower limit.
struct GainField {
  const char* name;
  const char* path;
  double ControllerSpec::*spec_member;    // direct member, or null with gains_member set
  double AdaptationGains::*gains_member;  // member of ControllerSpec::gains
  std::optional<double> GainUpdate::*update_member;
  bool strictly_positive;
};

const GainField kFields[] = {
    {"r1", "r1", &ControllerSpec::r1, nullptr, &GainUpdate::r1, true},
    {"r2", "r2", &ControllerSpec::r2, nullptr, &GainUpdate::r2, true},
    {"gamma_a", "gains.a", nullptr, &AdaptationGains::a, &GainUpdate::gamma_a, false},
    {"gamma_b", "gains.b", nullptr, &AdaptationGains::b, &GainUpdate::gamma_b, false},
    {"gamma_c", "gains.c", nullptr, &AdaptationGains::c, &GainUpdate::gamma_c, false},
    {"gamma_theta", "gains.theta", nullptr, &AdaptationGains::theta, &GainUpdate::gamma_theta, false},
    {"gamma_D", "gains.D", nullptr, &AdaptationGains::D, &GainUpdate::gamma_D, false},
    {"gamma_rho", "gains.rho", nullptr, &AdaptationGains::rho, &GainUpdate::gamma_rho, false},
    {"gamma_xi", "gains.xi", nullptr, &AdaptationGains::xi, &GainUpdate::gamma_xi, false},
    {"gamma_rho_knu", "gains.rho_knu", nullptr, &AdaptationGains::rho_knu, &GainUpdate::gamma_rho_knu, false},
    {"gamma_lambda", "gains.lambda", nullptr, &AdaptationGains::lambda, &GainUpdate::gamma_lambda, false},
    {"k1", "nonlinear_damping.k1", &ControllerSpec::k1, nullptr, &GainUpdate::k1, false},
    {"k2", "nonlinear_damping.k2", &ControllerSpec::k2, nullptr, &GainUpdate::k2, false},
    {"eps", "switching.eps", &ControllerSpec::eps, nullptr, &GainUpdate::eps, true},
    {"sigma", "sigma", &ControllerSpec::sigma, nullptr, &GainUpdate::sigma, false},
    {"kp", "pid.kp", &ControllerSpec::kp, nullptr, &GainUpdate::kp, false},
    {"ki", "pid.ki", &ControllerSpec::ki, nullptr, &GainUpdate::ki, false},
    {"kd", "pid.kd", &ControllerSpec::kd, nullptr, &GainUpdate::kd, false},
};

double& field_ref(ControllerSpec& c, const GainField& f) {
  return f.spec_member ? c.*(f.spec_member) : c.gains.*(f.gains_member);
}
double field_value(const ControllerSpec& c, const GainField& f) {
  return f.spec_member ? c.*(f.spec_member) : c.gains.*(f.gains_member);
}

std::optional<std::string> range_error(const GainField& f, double v) {
  if (!std::isfinite(v)) return "must be a finite number";
  if (f.strictly_positive && !(v > 0)) return "must be > 0";
  if (!f.strictly_positive && v < 0) return "must be >= 0";
  return std::nullopt;
}

}  // namespace

std::vector<Error> check_controller(const ControllerSpec& c, int motors) {
  std::vector<Error> errors;
  for (const GainField& f : kFields)
    if (auto e = range_error(f, field_value(c, f))) errors.push_back({ErrorKind::invalid, f.path, *e});
  if (c.basis.size() > 6) errors.push_back({ErrorKind::invalid, "basis", "at most 6 basis signals"});
  if (!(std::isfinite(c.mass_max) && c.mass_max >= 0)) errors.push_back({ErrorKind::invalid, "mass_max", "must be > 0"});
  if (c.max_failed_motors < -1 || c.max_failed_motors > motors - 1)
    errors.push_back({ErrorKind::invalid, "max_failed_motors", "must be within 0..motors-1 (assumption A1)"});
  if (!(std::isfinite(c.delta0) && (c.delta0 >= 0 || c.delta0 == -1.0)))
    errors.push_back({ErrorKind::invalid, "delta0", "must be >= 0"});
  if (c.projection) {
    const ProjectionSpec& p = *c.projection;
    if (!(p.rho_min >= 0 && p.rho_max > p.rho_min)) errors.push_back({ErrorKind::invalid, "projection.rho_max", "need 0 <= rho_min < rho_max"});
    if (!(p.rho_knu_min >= 0 && p.rho_knu_max > p.rho_knu_min))
      errors.push_back({ErrorKind::invalid, "projection.rho_knu_max", "need 0 <= rho_knu_min < rho_knu_max"});
  }
  if (c.unknown_disturbance_bounds && !c.failure_compensation && c.kind != ControllerKind::pid) {
    // Allowed: Theorem 4's bound estimation also works with the healthy law.
  }
  return errors;
}

std::optional<Error> apply_gains(ControllerSpec& c, const GainUpdate& u) {
  ControllerSpec next = c;
  for (const GainField& f : kFields) {
    const std::optional<double>& v = u.*(f.update_member);
    if (!v) continue;
    if (auto e = range_error(f, *v)) return Error{ErrorKind::invalid, f.name, *e};
    field_ref(next, f) = *v;
  }
  if (u.delta0) {
    if (!(std::isfinite(*u.delta0) && *u.delta0 >= 0)) return Error{ErrorKind::invalid, "delta0", "must be >= 0"};
    next.delta0 = *u.delta0;
  }
  if (u.switching) {
    if (*u.switching == "sign") {
      next.switching = SwitchingKind::sign;
    } else if (*u.switching == "sat") {
      next.switching = SwitchingKind::sat;
    } else {
      return Error{ErrorKind::invalid, "switching", "must be \"sign\" or \"sat\""};
    }
  }
  c = next;
  return std::nullopt;
}

const std::vector<const char*>& gain_names() {
  static const std::vector<const char*> names = [] {
    std::vector<const char*> v;
    for (const GainField& f : kFields) v.push_back(f.name);
    v.push_back("delta0");
    return v;
  }();
  return names;
}

std::optional<double> gain_value(const ControllerSpec& c, const char* name) {
  for (const GainField& f : kFields)
    if (std::strcmp(f.name, name) == 0) return field_value(c, f);
  if (std::strcmp(name, "delta0") == 0) return c.delta0;
  return std::nullopt;
}

}  // namespace hstsim
