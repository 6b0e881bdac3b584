#include "engine/core/gain_rules.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "engine/core/scenario.hpp"

namespace hstsim {

namespace {

/// One scalar setting: its flat REST name, its path inside the scenario's controller object,
/// where it lives in ControllerSpec (exactly one of the three members is set) and GainUpdate,
/// and its lower limit.
struct GainField {
  const char* name;
  const char* path;
  double ControllerSpec::*spec_member;    // direct member
  double AdaptationGains::*gains_member;  // member of ControllerSpec::gains
  std::optional<double> AdaptationGains::*scaled_member;  // a gain that may scale with the train
  std::optional<double> GainUpdate::*update_member;
  bool strictly_positive;
};

using C = ControllerSpec;
using G = AdaptationGains;
using U = GainUpdate;
const GainField kFields[] = {
    {"r1", "r1", &C::r1, nullptr, nullptr, &U::r1, true},
    {"r2", "r2", &C::r2, nullptr, nullptr, &U::r2, true},
    {"gamma_a", "gains.a", nullptr, &G::a, nullptr, &U::gamma_a, false},
    {"gamma_b", "gains.b", nullptr, &G::b, nullptr, &U::gamma_b, false},
    {"gamma_c", "gains.c", nullptr, &G::c, nullptr, &U::gamma_c, false},
    {"gamma_theta", "gains.theta", nullptr, &G::theta, nullptr, &U::gamma_theta, false},
    {"gamma_D", "gains.D", nullptr, &G::D, nullptr, &U::gamma_D, false},
    {"gamma_rho", "gains.rho", nullptr, nullptr, &G::rho, &U::gamma_rho, false},
    {"gamma_xi", "gains.xi", nullptr, nullptr, &G::xi, &U::gamma_xi, false},
    {"gamma_rho_knu", "gains.rho_knu", nullptr, nullptr, &G::rho_knu, &U::gamma_rho_knu, false},
    {"gamma_lambda", "gains.lambda", nullptr, &G::lambda, nullptr, &U::gamma_lambda, false},
    {"k1", "nonlinear_damping.k1", &C::k1, nullptr, nullptr, &U::k1, false},
    {"k2", "nonlinear_damping.k2", &C::k2, nullptr, nullptr, &U::k2, false},
    {"eps", "switching.eps", &C::eps, nullptr, nullptr, &U::eps, true},
    {"sigma", "sigma", &C::sigma, nullptr, nullptr, &U::sigma, false},
    {"kp", "pid.kp", &C::kp, nullptr, nullptr, &U::kp, false},
    {"ki", "pid.ki", &C::ki, nullptr, nullptr, &U::ki, false},
    {"kd", "pid.kd", &C::kd, nullptr, nullptr, &U::kd, false},
};

void set_field(ControllerSpec& c, const GainField& f, double v) {
  if (f.spec_member) c.*(f.spec_member) = v;
  else if (f.gains_member) c.gains.*(f.gains_member) = v;
  else c.gains.*(f.scaled_member) = v;
}
/// nullopt: a gain left to scale with the train.
std::optional<double> field_value(const ControllerSpec& c, const GainField& f) {
  if (f.spec_member) return c.*(f.spec_member);
  if (f.gains_member) return c.gains.*(f.gains_member);
  return c.gains.*(f.scaled_member);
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
    if (const std::optional<double> v = field_value(c, f))
      if (auto e = range_error(f, *v)) errors.push_back({ErrorKind::invalid, f.path, *e});
  if (c.basis.size() > static_cast<std::size_t>(kMaxBasisSignals))
    errors.push_back({ErrorKind::invalid, "basis", "at most " + std::to_string(kMaxBasisSignals) + " basis signals"});
  if (c.mass_max && !(std::isfinite(*c.mass_max) && *c.mass_max > 0))
    errors.push_back({ErrorKind::invalid, "bounds.mass_max", "must be > 0"});
  if (c.max_failed_motors && (*c.max_failed_motors < 0 || *c.max_failed_motors > motors - 1))
    errors.push_back({ErrorKind::invalid, "bounds.max_failed_motors", "must be within 0..motors-1 (assumption A1)"});
  if (c.delta0 && !(std::isfinite(*c.delta0) && *c.delta0 >= 0))
    errors.push_back({ErrorKind::invalid, "bounds.delta0", "must be >= 0"});
  if (c.projection) {
    const ProjectionSpec& p = *c.projection;
    if (!(p.rho_min >= 0 && p.rho_max > p.rho_min)) errors.push_back({ErrorKind::invalid, "projection.rho_max", "need 0 <= rho_min < rho_max"});
    if (!(p.rho_knu_min >= 0 && p.rho_knu_max > p.rho_knu_min))
      errors.push_back({ErrorKind::invalid, "projection.rho_knu_max", "need 0 <= rho_knu_min < rho_knu_max"});
  }
  return errors;
}

std::optional<Error> apply_gains(ControllerSpec& c, const GainUpdate& u) {
  ControllerSpec next = c;
  for (const GainField& f : kFields) {
    const std::optional<double>& v = u.*(f.update_member);
    if (!v) continue;
    if (auto e = range_error(f, *v)) return Error{ErrorKind::invalid, f.name, *e};
    set_field(next, f, *v);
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
  if (std::strcmp(name, "delta0") == 0) return c.delta0;  // unset: see design_bounds()
  return std::nullopt;
}

}  // namespace hstsim
