#pragma once
#include <limits>

namespace hstsim {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kGravity = 9.81;  // m/s^2, g of (2)
/// m/s^2 per degree of curvature: the curve resistance 0.004 D per unit mass of (3).
inline constexpr double kCurvature = 0.004;

}  // namespace hstsim
