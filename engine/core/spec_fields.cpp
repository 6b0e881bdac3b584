#include "engine/core/spec_fields.hpp"

#include <cmath>
#include <stdexcept>

namespace hstsim {

namespace {

using T = TrainSpec;
using I = InitialSpec;
using L = LimitsSpec;
using R = ReferenceTransition;
using M = ModeSpec;
using D = DisturbanceSpec;
using F = FaultSpec;

template <class S>
SpecField<S> required(SpecField<S> f) {
  f.required = true;
  return f;
}

template <class S>
SpecField<S> optional(const char* key, const char* unit, FieldRange range, std::optional<double> S::*member) {
  SpecField<S> f{key, unit, range};
  f.optional = member;
  return f;
}

/// The end of the interval that starts at `start`.
template <class S>
SpecField<S> end_after(const char* key, const char* unit, double S::*member, const char* start) {
  SpecField<S> f{key, unit, FieldRange::after_start, member};
  f.after = start;
  return f;
}

template <class S>
SpecField<S> when(SpecField<S> f, bool (*applies)(const S&)) {
  f.applies = applies;
  return f;
}

// In the order the reference tables list them.
const SpecField<Scenario> kGrid[] = {
    {"duration", "s", FieldRange::positive, &Scenario::duration},
    {"dt", "s", FieldRange::positive, &Scenario::dt},
    {"output_every", "s", FieldRange::positive, &Scenario::output_every},
};
const SpecField<T> kTrain[] = {
    {"mass", "kg", FieldRange::positive, &T::mass},
    {"motors", "", FieldRange::motor_count, nullptr, &T::motors},
    {"max_motor_force", "N", FieldRange::positive_or_none, &T::max_motor_force},
    {"length", "m", FieldRange::positive, &T::length},
    {"traction_efficiency", "", FieldRange::fraction_open, &T::traction_efficiency},
    {"regen_efficiency", "", FieldRange::fraction_closed, &T::regen_efficiency},
};
const SpecField<EffortCurve> kEffortCurve[] = {
    {"max_force", "N", FieldRange::positive_or_none, &EffortCurve::max_force},
    {"power", "W", FieldRange::positive_or_none, &EffortCurve::power},
};
const SpecField<EffortPoint> kEffortPoint[] = {
    required<EffortPoint>({"v", "m/s", FieldRange::finite, &EffortPoint::v}),
    required<EffortPoint>({"force", "N", FieldRange::non_negative, &EffortPoint::force}),
};
const SpecField<ReferenceSpec> kReference[] = {
    {"x0", "m", FieldRange::finite, &ReferenceSpec::x0},
};
// A term's numbers are in the unit of the signal it belongs to, but for its frequency, phase and rate.
using Term = SignalTerm;
const SpecField<Term> kConstTerm[] = {
    required<Term>({"const", "", FieldRange::finite, &Term::amp}),
};
const SpecField<Term> kSineTerm[] = {
    required<Term>({"amp", "", FieldRange::finite, &Term::amp}),
    required<Term>({"omega", "rad/s", FieldRange::finite, &Term::omega}),
    {"phase", "rad", FieldRange::finite, &Term::phase},
};
const SpecField<Term> kExpRiseTerm[] = {
    required<Term>({"amp", "", FieldRange::finite, &Term::amp}),
    required<Term>({"rate", "1/s", FieldRange::non_negative, &Term::rate}),
};
const SignalTermShape kTermShapes[] = {
    {Term::Kind::constant, "const", kConstTerm, true},
    {Term::Kind::sine, "sine", kSineTerm},
    {Term::Kind::exp_rise, "exp_rise", kExpRiseTerm},
};
const SpecField<I> kInitial[] = {
    {"x", "m", FieldRange::finite, &I::x},
    {"v", "m/s", FieldRange::finite, &I::v},
    {"estimate_ratio", "", FieldRange::positive, &I::estimate_ratio},
};
const SpecField<L> kLimits[] = {
    {"max_abs_e", "m", FieldRange::positive, &L::max_abs_e},
    {"max_abs_v", "m/s", FieldRange::positive, &L::max_abs_v},
    {"comfort_jerk", "m/s^3", FieldRange::positive, &L::comfort_jerk},
};
const SpecField<R> kTransition[] = {
    required<R>({"t0", "s", FieldRange::finite, &R::t0}),
    required<R>({"t1", "s", FieldRange::finite, &R::t1}),
    required<R>({"v0", "m/s", FieldRange::finite, &R::v0}),
    required<R>({"v1", "m/s", FieldRange::finite, &R::v1}),
};
const SpecField<M> kModeStart[] = {
    when<M>({"from", "s", FieldRange::non_negative, &M::from}, [](const M& m) { return !m.at_position; }),
    when(optional<M>("at_position", "m", FieldRange::finite, &M::at_position),
         +[](const M& m) { return m.at_position.has_value(); }),  // not written null: absent is by time
};
const SpecField<M> kMode[] = {
    {"mass", "kg", FieldRange::non_negative, &M::mass},
    {"a", "m/s^2", FieldRange::finite, &M::a},
    {"b", "1/s", FieldRange::finite, &M::b},
    {"c", "1/m", FieldRange::finite, &M::c},
    {"theta_deg", "degrees", FieldRange::angle_deg, &M::theta_deg},
    {"D", "", FieldRange::finite, &M::D},
};
const SpecField<D> kDisturbance[] = {
    required<D>({"from", "s", FieldRange::non_negative, &D::from}),
    end_after<D>("to", "s", &D::to, "from"),
    optional<D>("bound", "N", FieldRange::non_negative_or_none, &D::bound),
};
const SpecField<ProjectionSpec> kProjection[] = {
    {"rho_min", "kg", FieldRange::non_negative, &ProjectionSpec::rho_min},
    end_after<ProjectionSpec>("rho_max", "kg", &ProjectionSpec::rho_max, "rho_min"),
    {"rho_knu_min", "", FieldRange::non_negative, &ProjectionSpec::rho_knu_min},
    end_after<ProjectionSpec>("rho_knu_max", "", &ProjectionSpec::rho_knu_max, "rho_knu_min"),
};
const SpecField<F> kFault[] = {
    when<F>({"id", "", FieldRange::assigned_id, nullptr, &F::id}, [](const F& f) { return f.id != 0; }),  // 0: assigned
    required<F>({"motor", "", FieldRange::train_motor, nullptr, &F::motor}),
    required<F>({"from", "s", FieldRange::non_negative, &F::from}),
    end_after<F>("to", "s", &F::to, "from"),
    when<F>({"effectiveness", "", FieldRange::share, &F::effectiveness},
            [](const F& f) { return f.kind == FaultSpec::Kind::effectiveness; }),
    optional<F>("unparam_bound", "N", FieldRange::non_negative, &F::unparam_bound),
};

}  // namespace

std::span<const SpecField<Scenario>> grid_fields() { return kGrid; }
std::span<const SpecField<TrainSpec>> train_fields() { return kTrain; }
std::span<const SpecField<EffortCurve>> effort_curve_fields() { return kEffortCurve; }
std::span<const SpecField<EffortPoint>> effort_point_fields() { return kEffortPoint; }
std::span<const SpecField<ReferenceSpec>> reference_fields() { return kReference; }
std::span<const SignalTermShape> signal_term_shapes() { return kTermShapes; }
const SignalTermShape& signal_term_shape(SignalTerm::Kind kind) {
  for (const SignalTermShape& s : kTermShapes)
    if (s.kind == kind) return s;
  throw std::logic_error("a kind of signal term without a shape");
}
std::span<const SpecField<InitialSpec>> initial_fields() { return kInitial; }
std::span<const SpecField<LimitsSpec>> limits_fields() { return kLimits; }
std::span<const SpecField<ReferenceTransition>> transition_fields() { return kTransition; }
std::span<const SpecField<ModeSpec>> mode_start_fields() { return kModeStart; }
std::span<const SpecField<ModeSpec>> mode_fields() { return kMode; }
std::span<const SpecField<ProjectionSpec>> projection_fields() { return kProjection; }
std::span<const SpecField<DisturbanceSpec>> disturbance_fields() { return kDisturbance; }
std::span<const SpecField<FaultSpec>> fault_fields() { return kFault; }

std::optional<std::string> range_violation(FieldRange range, double v) {
  switch (range) {
    case FieldRange::positive_or_none:
      if (!(v > 0.0)) return "must be > 0 (or null for no limit)";
      return std::nullopt;
    case FieldRange::non_negative_or_none:
      if (!(std::isfinite(v) && v >= 0.0)) return "must be >= 0 or null";
      return std::nullopt;
    case FieldRange::share:
      if (!(v >= 0.0 && v <= 1.0)) return "must be within [0, 1]";
      return std::nullopt;
    case FieldRange::motor_count:
      if (v < 1) return "must be >= 1";
      if (v > kMaxMotors) return "must be <= " + std::to_string(kMaxMotors);
      return std::nullopt;
    case FieldRange::assigned_id:
      if (v < 0) return "must be >= 1";
      return std::nullopt;
    case FieldRange::train_motor:
    case FieldRange::after_start:
      return std::nullopt;  // see the declaration
    default:
      break;
  }
  if (!std::isfinite(v)) return "must be a finite number";
  switch (range) {
    case FieldRange::positive:
      if (!(v > 0.0)) return "must be > 0";
      break;
    case FieldRange::non_negative:
      if (v < 0.0) return "must be >= 0";
      break;
    case FieldRange::fraction_open:
      if (!(v > 0.0 && v <= 1.0)) return "must be in (0, 1]";
      break;
    case FieldRange::fraction_closed:
      if (!(v >= 0.0 && v <= 1.0)) return "must be in [0, 1]";
      break;
    case FieldRange::angle_deg:
      if (!(std::abs(v) < 90.0)) return "must be within (-90, 90) degrees";
      break;
    default:
      break;
  }
  return std::nullopt;
}

std::string range_rule(FieldRange range, const char* after) {
  switch (range) {
    case FieldRange::finite: return "finite";
    case FieldRange::positive: return "> 0";
    case FieldRange::non_negative: return ">= 0";
    case FieldRange::positive_or_none: return "> 0";
    case FieldRange::non_negative_or_none: return ">= 0";
    case FieldRange::fraction_open: return "in (0, 1]";
    case FieldRange::fraction_closed: return "in [0, 1]";
    case FieldRange::share: return "within [0, 1]";
    case FieldRange::angle_deg: return "within (-90, 90)";
    case FieldRange::motor_count: return "1.." + std::to_string(kMaxMotors);
    case FieldRange::train_motor: return "1..`train.motors`";
    case FieldRange::assigned_id: return ">= 1";
    case FieldRange::after_start: return std::string("> `") + (after ? after : "") + "`";
  }
  return "";
}

}  // namespace hstsim
