#pragma once
// A railway line as engineers describe it (engine/MODEL.md, "Lines"): stretches of track between
// kilometre posts with their gradient, curvature, tunnel and speed limit, the stations where the
// train stops, and how the automatic train operation drives between them. Plain data in SI
// units; expand_line() (line.hpp) turns it into modes by position and a reference x_m(t).

#include <string>
#include <vector>

#include "engine/core/mode_spec.hpp"

namespace hstsim {

/// One stretch of track [from, to) in metres along the line; the sections of a line are sorted
/// and contiguous (each starts where the previous one ends).
struct LineSection {
  double from = 0.0;               // m
  double to = 0.0;                 // m, > from
  double gradient_permille = 0.0;  // per mille, + uphill in the running direction, within +-100
  double curvature = 0.0;          // 1/m, 0 = straight, 1 / radius otherwise (either hand), <= 1
  bool tunnel = false;             // the air drag c is multiplied by LineSpec::tunnel_drag_factor
  double speed_limit = 0.0;        // m/s, > 0
  std::string name;                // optional label ("Tunnel Hochwald")
  bool operator==(const LineSection&) const = default;
};

struct LineStation {
  std::string name;
  double position = 0.0;  // m along the line, within [first section's from, last section's to]
  double dwell = 0.0;     // s, standing time (the first station's: the wait before departure)
  bool operator==(const LineStation&) const = default;
};

/// How the automatic train operation drives: the comfort limits of the generated reference.
struct DrivingSpec {
  double max_acceleration = 0.5;  // m/s^2, > 0
  double max_deceleration = 0.5;  // m/s^2, > 0 (a magnitude)
  double max_jerk = 0.4;          // m/s^3, > 0
  double speed_margin = 0.0;      // m/s the reference keeps below every limit, >= 0
  bool operator==(const DrivingSpec&) const = default;
};

struct LineSpec {
  std::string name;
  std::string description;
  std::vector<LineSection> sections;
  std::vector<LineStation> stations;  // sorted by position; at least two (origin and terminus)
  double tunnel_drag_factor = 2.0;    // -, c in a tunnel is this times c in the open, > 0
  DrivingSpec driving;
  /// The train on open, level, straight track: a, b, c and mass are taken from it (its from,
  /// theta_deg, D, ramp and at_position are not used).
  ModeSpec base = paper_mode();
  bool operator==(const LineSpec&) const = default;
};

}  // namespace hstsim
