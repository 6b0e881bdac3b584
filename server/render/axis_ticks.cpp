#include "server/render/axis_ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hstsim::render {

namespace {

const char* const kSuperscript[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};

std::string superscript(int n) {
  std::string out = n < 0 ? "⁻" : "";
  const std::string digits = std::to_string(std::abs(n));
  for (char c : digits) out += kSuperscript[c - '0'];
  return out;
}

}  // namespace

double nice_step(double lo, double hi, double target_count) {
  const double raw = (hi - lo) / std::max(1.0, target_count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double m = norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0;
  return m * mag;
}

std::string format_tick(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 12), value);
  std::string s = buf;
  if (s[0] == '-') {
    // "-0.0" is zero: print it unsigned.
    if (s.find_first_not_of("-0.") == std::string::npos) return s.substr(1);
    return "−" + s.substr(1);
  }
  return s;
}

AxisTicks make_ticks(double lo, double hi, double step) {
  AxisTicks ticks;
  ticks.step = step;
  const double eps = 1e-9;
  const double k0 = std::ceil(lo / step - eps);
  const double k1 = std::floor(hi / step + eps);
  for (double k = k0; k <= k1 && ticks.values.size() < 1000; k += 1.0) ticks.values.push_back(k * step);

  double max_abs = 0.0;
  for (double v : ticks.values) max_abs = std::max(max_abs, std::abs(v));
  // Labels stay short: 10⁵ and up, or below 10⁻², move the power of ten to the multiplier.
  if (max_abs >= 1e5 || (max_abs > 0.0 && max_abs < 1e-2)) ticks.exponent = static_cast<int>(std::floor(std::log10(max_abs)));
  const double scale = std::pow(10.0, -ticks.exponent);
  const double scaled_step = step * scale;
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(scaled_step) - 1e-9)));
  for (double v : ticks.values) ticks.labels.push_back(format_tick(v * scale, decimals));
  if (ticks.exponent != 0) ticks.multiplier = "×10" + superscript(ticks.exponent);
  return ticks;
}

void round_limits(double& lo, double& hi, double target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) {
    lo = 0.0;
    hi = 1.0;
    return;
  }
  if (hi - lo <= 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
    const double half = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= half;
    hi += half;
  }
  const double pad = 0.03 * (hi - lo);
  const double plo = lo - pad, phi = hi + pad;
  // Out to the minor ticks (a fifth of a 1- or 5-step, a quarter of a 2-step) rather than the
  // major ones: a major step of headroom would waste up to a third of the panel.
  const double step = nice_step(plo, phi, target_count);
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  const double minor = step / (std::abs(mantissa - 2.0) < 1e-6 ? 4.0 : 5.0);
  lo = std::floor(plo / minor + 1e-9) * minor;
  hi = std::ceil(phi / minor - 1e-9) * minor;
}

}  // namespace hstsim::render
