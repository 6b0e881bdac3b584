#pragma once
// The scalar settings of the flat scenario sections (train, initial, limits), each listed once
// with its key, unit and range. The list drives the codec's reader and writer, the scenario's
// validation (its paths and messages) and the check of server/INTERFACES.md's tables; the
// default of each is the struct's own (scenario.hpp). The controller's settings have their list
// in gain_rules.hpp.

#include <optional>
#include <span>
#include <string>

#include "engine/core/field_checker.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim {

/// What values a setting may take. Each has one message for what breaks it and one rule text
/// for documents.
enum class FieldRange {
  finite,            // any finite number
  positive,          // > 0
  non_negative,      // >= 0
  positive_or_none,  // > 0, or +infinity (null in a file): no limit
  fraction_open,     // in (0, 1]
  fraction_closed,   // in [0, 1]
  motor_count,       // a whole number within 1..kMaxMotors
};

inline constexpr int kMaxMotors = 1024;

/// One scalar setting of a section S: a double or an int member (exactly one is set).
template <class S>
struct SpecField {
  const char* key;   // "mass"
  const char* unit;  // SI; "" for a pure number
  FieldRange range;
  double S::*number = nullptr;
  int S::*integer = nullptr;

  double value(const S& s) const { return number ? s.*number : static_cast<double>(s.*integer); }
  /// Whether a file may hold null for it (read as +infinity).
  bool nullable() const { return range == FieldRange::positive_or_none; }
};

std::span<const SpecField<TrainSpec>> train_fields();
std::span<const SpecField<InitialSpec>> initial_fields();
std::span<const SpecField<LimitsSpec>> limits_fields();

/// What is wrong with `v` for `range`, as validation reports it ("must be > 0"); nullopt: within.
std::optional<std::string> range_violation(FieldRange range, double v);

/// The rule as the reference tables state it: "> 0", "in (0, 1]", "1..1024".
std::string range_rule(FieldRange range);

/// Every field of `fields` checked in `s`, errors under "SECTION.key".
template <class S>
void check_fields(FieldChecker& ck, const char* section, std::span<const SpecField<S>> fields, const S& s) {
  for (const SpecField<S>& f : fields)
    if (std::optional<std::string> e = range_violation(f.range, f.value(s)))
      ck.fail(std::string(section) + "." + f.key, std::move(*e));
}

}  // namespace hstsim
