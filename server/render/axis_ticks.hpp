#pragma once
// Round tick values (steps of 1, 2 or 5 times a power of ten) and their labels.

#include <string>
#include <vector>

namespace hstsim::render {

/// The ticks of one axis. Labels are `values / 10^exponent`; when exponent != 0 the axis shows
/// `multiplier` ("×10⁵") once instead of long labels.
struct AxisTicks {
  double step = 0.0;  // data units between ticks
  std::vector<double> values;
  std::vector<std::string> labels;  // UTF-8, U+2212 for minus
  int exponent = 0;
  std::string multiplier;  // "" when exponent == 0
};

/// The 1-2-5 step closest to (hi - lo) / target_count (target_count >= 1). hi > lo.
double nice_step(double lo, double hi, double target_count);

/// The multiples of `step` in [lo, hi] (a tick within 1e-9 step of an end counts), labelled.
AxisTicks make_ticks(double lo, double hi, double step);

/// Round limits around [lo, hi] for auto-scaled axes: padded by 3 % of the range, then out to the
/// next minor tick of the step nice_step picks for `target_count` ticks. Flat or empty data
/// (lo == hi, or not finite) still gets a non-empty range.
void round_limits(double& lo, double& hi, double target_count);

/// "1.5", "−20", "0" (never "−0"): `decimals` digits after the point, U+2212 as minus.
std::string format_tick(double value, int decimals);

}  // namespace hstsim::render
