#pragma once
// Lines for the line tests, and the rules a reference must keep written out independently of
// engine/core/line_reference.cpp (from the sections themselves, not from head_speed_caps()).

#include <algorithm>
#include <limits>
#include <string>

#include "engine/core/line.hpp"

namespace hstsim::fixtures {

inline constexpr double kKmh = 1.0 / 3.6;  // m/s per km/h

inline LineSection section(double from_km, double to_km, double limit_kmh, double gradient = 0.0,
                           double radius_m = 0.0, bool tunnel = false) {
  LineSection s;
  s.from = from_km * 1000.0;
  s.to = to_km * 1000.0;
  s.speed_limit = limit_kmh * kKmh;
  s.gradient_permille = gradient;
  s.curvature = radius_m > 0 ? 1.0 / radius_m : 0.0;
  s.tunnel = tunnel;
  return s;
}

inline LineStation station(const std::string& name, double km, double dwell) { return {name, km * 1000.0, dwell}; }

/// A 20 km line: a station throat at 80 km/h, 300 km/h open line with a 12 per mille climb, a
/// 160 km/h restriction over a curve, a tunnel, and the terminus throat.
inline LineSpec synthetic_20km() {
  LineSpec l;
  l.name = "synthetic-20km";
  l.sections = {section(0, 0.6, 80),
                section(0.6, 4, 300),
                section(4, 7, 300, 12),
                section(7, 7.8, 160, 12, 1500),
                section(7.8, 9, 300, -8),
                section(9, 12.5, 300, -8, 0, true),
                section(12.5, 19.2, 300, 0, 7000),
                section(19.2, 20, 80)};
  l.stations = {station("Origin", 0.2, 30), station("Terminus", 19.8, 60)};
  return l;
}

/// The lowest limit anywhere under the train (head at x, tail at x - length, both inside the
/// line) less the margin: what the reference's speed at head position x must not exceed.
inline double limit_under_train(const LineSpec& line, double x, double length) {
  double lim = std::numeric_limits<double>::infinity();
  for (const LineSection& s : line.sections)
    if (s.from <= x && s.to > x - length) lim = std::min(lim, s.speed_limit);
  return lim - line.driving.speed_margin;
}

}  // namespace hstsim::fixtures
