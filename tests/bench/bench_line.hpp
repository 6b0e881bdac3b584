#pragma once
// A made-up 100 km high-speed line for the engine benchmark (BM_Line100km), shaped like the
// example line of assets/lines: station throats at 160-200 km/h, 300-350 km/h open line, 10-20
// per mille gradients, curves of 3.5-8 km radius with their restrictions, two tunnels, three
// stations. Written in code so that the benchmark measures the engine, not the codec.

#include "engine/core/line_spec.hpp"

namespace hstsim::bench {

inline LineSpec line_100km() {
  struct Row {
    double from_km, to_km, limit_kmh, gradient, radius_m;
    bool tunnel;
  };
  const Row rows[] = {
      {0.0, 1.5, 160, 0, 0, false},    {1.5, 8.0, 300, 5, 0, false},      {8.0, 14.0, 350, 12, 7000, false},
      {14.0, 19.5, 300, 20, 0, true},  {19.5, 30.0, 350, 0, 0, false},    {30.0, 34.0, 250, -15, 4000, false},
      {34.0, 46.0, 350, -10, 0, false}, {46.0, 49.5, 200, 0, 0, false},   {49.5, 60.0, 350, 10, 0, false},
      {60.0, 67.0, 300, 18, 0, true},  {67.0, 75.0, 350, -12, 8000, false}, {75.0, 85.0, 350, 0, 0, false},
      {85.0, 90.0, 230, -18, 3500, false}, {90.0, 98.5, 300, -5, 0, false}, {98.5, 100.0, 160, 0, 0, false},
  };
  LineSpec l;
  l.name = "bench-100km";
  for (const Row& r : rows) {
    LineSection s;
    s.from = r.from_km * 1000.0;
    s.to = r.to_km * 1000.0;
    s.speed_limit = r.limit_kmh / 3.6;
    s.gradient_permille = r.gradient;
    s.curvature = r.radius_m > 0 ? 1.0 / r.radius_m : 0.0;
    s.tunnel = r.tunnel;
    l.sections.push_back(s);
  }
  l.stations = {{"Nordstadt", 500.0, 60.0}, {"Mittelfeld", 48000.0, 120.0}, {"Suedhafen", 99500.0, 0.0}};
  return l;
}

}  // namespace hstsim::bench
