#pragma once
#include <limits>

namespace hstsim {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kGravity = 9.81;  // m/s^2, g of (2)

}  // namespace hstsim
