#include "engine/core/spec_fields.hpp"

#include <cmath>

namespace hstsim {

namespace {

using T = TrainSpec;
using I = InitialSpec;
using L = LimitsSpec;

// In the order the reference tables list them.
const SpecField<T> kTrain[] = {
    {"mass", "kg", FieldRange::positive, &T::mass},
    {"motors", "", FieldRange::motor_count, nullptr, &T::motors},
    {"max_motor_force", "N", FieldRange::positive_or_none, &T::max_motor_force},
    {"length", "m", FieldRange::positive, &T::length},
    {"traction_efficiency", "", FieldRange::fraction_open, &T::traction_efficiency},
    {"regen_efficiency", "", FieldRange::fraction_closed, &T::regen_efficiency},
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

}  // namespace

std::span<const SpecField<TrainSpec>> train_fields() { return kTrain; }
std::span<const SpecField<InitialSpec>> initial_fields() { return kInitial; }
std::span<const SpecField<LimitsSpec>> limits_fields() { return kLimits; }

std::optional<std::string> range_violation(FieldRange range, double v) {
  switch (range) {
    case FieldRange::positive_or_none:
      if (!(v > 0.0)) return "must be > 0 (or null for no limit)";
      return std::nullopt;
    case FieldRange::motor_count:
      if (v < 1) return "must be >= 1";
      if (v > kMaxMotors) return "must be <= " + std::to_string(kMaxMotors);
      return std::nullopt;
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
    default:
      break;
  }
  return std::nullopt;
}

std::string range_rule(FieldRange range) {
  switch (range) {
    case FieldRange::finite: return "finite";
    case FieldRange::positive: return "> 0";
    case FieldRange::non_negative: return ">= 0";
    case FieldRange::positive_or_none: return "> 0";
    case FieldRange::fraction_open: return "in (0, 1]";
    case FieldRange::fraction_closed: return "in [0, 1]";
    case FieldRange::motor_count: return "1.." + std::to_string(kMaxMotors);
  }
  return "";
}

}  // namespace hstsim
