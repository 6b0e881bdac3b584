#pragma once
// Longitudinal train dynamics per unit mass, (7)-(8) with the unparameterizable parts of (59):
//     x1' = x2
//     x2' = m F - a - (b + Delta b) x2 - (c + Delta c) x2^2 - g vartheta - kCurvature D + dbar
// (kCurvature = 0.004, constants.hpp; engine/MODEL.md, "The plant" and "Units").

namespace hstsim {

/// The plant's coefficients at one instant, indicators of (9)-(10) already applied.
struct PlantCoefficients {
  double m;           // 1/kg, 1/M
  double a;           // m/s^2, rolling resistance
  double b;           // 1/s, linear resistance incl. Delta b
  double c;           // 1/m, quadratic resistance incl. Delta c
  double g_vartheta;  // m/s^2, g sin(theta), grade (2)
  double curve;       // m/s^2, kCurvature D, curvature (3)
};

/// x2' of (8)/(59) [m/s^2] for speed x2 [m/s], traction F [N] and disturbance dbar = d/M [m/s^2].
inline double train_acceleration(const PlantCoefficients& p, double x2, double F, double dbar) {
  return p.m * F - p.a - p.b * x2 - p.c * x2 * x2 - p.g_vartheta - p.curve + dbar;
}

}  // namespace hstsim
