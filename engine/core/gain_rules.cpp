#include "engine/core/gain_rules.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "engine/core/enum_names.hpp"
#include "engine/core/plugin_law.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim {

namespace {

/// One scalar setting: what the world sees of it (GainInfo), and where it lives in
/// ControllerSpec (exactly one of the four members is set).
struct GainField {
  GainInfo info;
  double ControllerSpec::*spec_member;                    // a direct member
  double AdaptationGains::*gains_member;                  // a member of ControllerSpec::gains
  std::optional<double> AdaptationGains::*scaled_member;  // a gain that may scale with the train
  std::optional<double> ControllerSpec::*bound_member;    // a designer bound that may be derived
  unsigned users;  // the controller kinds whose law reads it (bit per ControllerKind)
};

constexpr unsigned kind_bit(ControllerKind k) { return 1u << static_cast<unsigned>(k); }
// The adaptive law reads everything but the PID's gains; the fixed-gain law is its backstepping
// part with every estimate frozen (engine/MODEL.md, "Controller family"); the PID reads only its own three.
constexpr unsigned kAdaptiveLaw = kind_bit(ControllerKind::adaptive);
constexpr unsigned kBackstepping = kind_bit(ControllerKind::adaptive) | kind_bit(ControllerKind::fixed_gain);
constexpr unsigned kPidLaw = kind_bit(ControllerKind::pid);

using C = ControllerSpec;
using G = AdaptationGains;
using U = GainUpdate;
// Units follow from each law with z2 in m/s (engine/MODEL.md): e.g. a_h' = -Gamma_a z2 chi_a
// makes Gamma_a 1/s^2, rho_h' = -Gamma_m z2 w (w in m/s^2, rho_h in kg) makes it kg s^2/m^2.
const GainField kFields[] = {
    {{"r1", "r1", "r₁", "1/s", "backstepping gain on z₁", true, &U::r1}, &C::r1, nullptr, nullptr, nullptr, kBackstepping},
    {{"r2", "r2", "r₂", "1/s", "backstepping gain on z₂", true, &U::r2}, &C::r2, nullptr, nullptr, nullptr, kBackstepping},
    {{"gamma_a", "gains.a", "Γₐ", "1/s^2", "adaptation gain of â", false, &U::gamma_a}, nullptr, &G::a, nullptr, nullptr, kAdaptiveLaw},
    {{"gamma_b", "gains.b", "Γ_b", "1/m^2", "adaptation gain of b̂", false, &U::gamma_b}, nullptr, &G::b, nullptr, nullptr, kAdaptiveLaw},
    {{"gamma_c", "gains.c", "Γ_c", "s^2/m^4", "adaptation gain of ĉ", false, &U::gamma_c}, nullptr, &G::c, nullptr, nullptr, kAdaptiveLaw},
    {{"gamma_theta", "gains.theta", "Γ_θ", "s^2/m^2", "adaptation gain of the slope estimate", false, &U::gamma_theta},
     nullptr, &G::theta, nullptr, nullptr, kAdaptiveLaw},
    {{"gamma_D", "gains.D", "Γ_D", "s^2/m^2", "adaptation gain of the curvature estimate", false, &U::gamma_D},
     nullptr, &G::D, nullptr, nullptr, kAdaptiveLaw},
    {{"gamma_rho", "gains.rho", "Γ_ρ", "kg s^2/m^2", "adaptation gain of ρ̂ (1/mass)", false, &U::gamma_rho},
     nullptr, nullptr, &G::rho, nullptr, kAdaptiveLaw},
    {{"gamma_xi", "gains.xi", "Γ_ξ", "N/m", "adaptation gain of ξ̂ (failed force)", false, &U::gamma_xi},
     nullptr, nullptr, &G::xi, nullptr, kAdaptiveLaw},
    {{"gamma_rho_knu", "gains.rho_knu", "Γ_ρkν", "1/J", "adaptation gain of ρ̂ₖᵥ (1/healthy motors)", false, &U::gamma_rho_knu},
     nullptr, nullptr, &G::rho_knu, nullptr, kAdaptiveLaw},
    {{"gamma_lambda", "gains.lambda", "Γ_λ", "1/s^2", "adaptation gain of the disturbance bound λ̂", false, &U::gamma_lambda},
     nullptr, &G::lambda, nullptr, nullptr, kAdaptiveLaw},
    {{"k1", "nonlinear_damping.k1", "k₁", "s/m^2", "nonlinear damping, z₂ x₂²", false, &U::k1}, &C::k1, nullptr, nullptr, nullptr, kBackstepping},
    {{"k2", "nonlinear_damping.k2", "k₂", "s^3/m^4", "nonlinear damping, z₂ x₂⁴", false, &U::k2}, &C::k2, nullptr, nullptr, nullptr, kBackstepping},
    {{"eps", "switching.eps", "ε", "m/s", "boundary layer of sat(z₂/ε)", true, &U::eps}, &C::eps, nullptr, nullptr, nullptr, kBackstepping},
    {{"sigma", "sigma", "σ", "1/s", "σ-modification leakage", false, &U::sigma}, &C::sigma, nullptr, nullptr, nullptr, kAdaptiveLaw},
    {{"delta0", "bounds.delta0", "δ₀", "N", "bound of the unparameterizable terms", false, &U::delta0},
     nullptr, nullptr, nullptr, &C::delta0, kBackstepping},
    {{"kp", "pid.kp", "k_p", "N/m", "PID baseline, proportional", false, &U::kp}, &C::kp, nullptr, nullptr, nullptr, kPidLaw},
    {{"ki", "pid.ki", "k_i", "N/(m s)", "PID baseline, integral", false, &U::ki}, &C::ki, nullptr, nullptr, nullptr, kPidLaw},
    {{"kd", "pid.kd", "k_d", "N s/m", "PID baseline, derivative", false, &U::kd}, &C::kd, nullptr, nullptr, nullptr, kPidLaw},
};

/// v nullopt: unsets a gain that may be unset; ignored for the others.
void set_field(ControllerSpec& c, const GainField& f, std::optional<double> v) {
  if (f.scaled_member) c.gains.*(f.scaled_member) = v;
  else if (f.bound_member) c.*(f.bound_member) = v;
  else if (!v) return;
  else if (f.spec_member) c.*(f.spec_member) = *v;
  else c.gains.*(f.gains_member) = *v;
}

GainUnset unset_of(const GainField& f) {
  if (f.scaled_member) return GainUnset::scales_with_train;
  if (f.bound_member) return GainUnset::derived;
  return GainUnset::never;
}

const GainField* field_named(const char* name) {
  for (const GainField& f : kFields)
    if (std::strcmp(f.info.name, name) == 0) return &f;
  return nullptr;
}
/// nullopt: a gain left to scale with the train, or a bound left to be derived.
std::optional<double> field_value(const ControllerSpec& c, const GainField& f) {
  if (f.spec_member) return c.*(f.spec_member);
  if (f.gains_member) return c.gains.*(f.gains_member);
  if (f.scaled_member) return c.gains.*(f.scaled_member);
  return c.*(f.bound_member);
}


std::optional<std::string> range_error(const GainField& f, double v) {
  if (!std::isfinite(v)) return "must be a finite number";
  if (f.info.strictly_positive && !(v > 0)) return "must be > 0";
  if (!f.info.strictly_positive && v < 0) return "must be >= 0";
  return std::nullopt;
}

}  // namespace

std::vector<Error> check_controller(const ControllerSpec& c, int motors) {
  std::vector<Error> errors;
  for (const GainField& f : kFields)
    if (const std::optional<double> v = field_value(c, f))
      if (auto e = range_error(f, *v)) errors.push_back({ErrorKind::invalid, f.info.path, *e});
  if (c.basis.size() > static_cast<std::size_t>(kMaxBasisSignals))
    errors.push_back({ErrorKind::invalid, "basis", "at most " + std::to_string(kMaxBasisSignals) + " basis signals"});
  if (c.mass_max && !(std::isfinite(*c.mass_max) && *c.mass_max > 0))
    errors.push_back({ErrorKind::invalid, "bounds.mass_max", "must be > 0"});
  if (c.max_failed_motors && (*c.max_failed_motors < 0 || *c.max_failed_motors > motors - 1))
    errors.push_back({ErrorKind::invalid, "bounds.max_failed_motors", "must be within 0..motors-1 (assumption A1)"});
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
    const std::optional<double>& v = u.*(f.info.update);
    if (!v) continue;
    if (auto e = range_error(f, *v)) return Error{ErrorKind::invalid, f.info.name, *e};
    set_field(next, f, *v);
  }
  if (u.switching) {
    const std::optional<SwitchingKind> kind = kSwitchingKinds.value_of(*u.switching);
    if (!kind) return Error{ErrorKind::invalid, "switching", kSwitchingKinds.must_be()};
    next.switching = *kind;
  }
  for (const auto& [flat, v] : u.plugin) {
    const hstsim_controller* law = c.kind == ControllerKind::plugin ? c.plugin.law.get() : nullptr;
    if (!law) return Error{ErrorKind::invalid, flat, "is a plugin law's parameter; this run's controller is " +
                                                        std::string(kControllerKinds.name_of(c.kind))};
    const int i = plugin_param_index(*law, flat, true);
    if (i < 0) {
      std::string declared;
      for (int k = 0; k < law->n_params; ++k) declared += (k ? ", " : "") + plugin_gain_name(*law, k);
      return Error{ErrorKind::invalid, flat, "is no parameter of the plugin law \"" + std::string(law->name) + "\" (" +
                                                 (declared.empty() ? "it declares none" : declared) + ")"};
    }
    if (auto e = plugin_param_range_error(*law, i, v)) return Error{ErrorKind::invalid, flat, *e};
    next.plugin.params[law->params[i].name] = v;
  }
  c = next;
  return std::nullopt;
}

std::optional<GainUpdate> gains_used_by(const ControllerSpec& c, const GainUpdate& u) {
  const ControllerKind kind = c.kind;
  GainUpdate used;
  bool any = false;
  if (kind == ControllerKind::plugin && c.plugin.law)
    for (const auto& [flat, v] : u.plugin)
      if (plugin_param_index(*c.plugin.law, flat, true) >= 0) {
        used.plugin[flat] = v;
        any = true;
      }
  for (const GainField& f : kFields) {
    const std::optional<double>& v = u.*(f.info.update);
    if (v && (f.users & kind_bit(kind))) {
      used.*(f.info.update) = v;
      any = true;
    }
  }
  // The switching function is the backstepping law's robust term.
  if (u.switching && (kBackstepping & kind_bit(kind))) {
    used.switching = u.switching;
    any = true;
  }
  if (!any) return std::nullopt;
  return used;
}

const std::vector<GainInfo>& gain_table() {
  static const std::vector<GainInfo> table = [] {
    std::vector<GainInfo> v;
    for (const GainField& f : kFields) {
      v.push_back(f.info);
      v.back().unset = unset_of(f);
    }
    return v;
  }();
  return table;
}

const std::vector<const char*>& gain_names() {
  static const std::vector<const char*> names = [] {
    std::vector<const char*> v;
    for (const GainField& f : kFields) v.push_back(f.info.name);
    return v;
  }();
  return names;
}

void set_gain_value(ControllerSpec& c, const char* name, std::optional<double> value) {
  if (const GainField* f = field_named(name)) set_field(c, *f, value);
}

std::optional<double> gain_value(const ControllerSpec& c, const char* name) {
  if (const GainField* f = field_named(name)) return field_value(c, *f);  // delta0 unset: see design_bounds()
  return std::nullopt;
}

}  // namespace hstsim
