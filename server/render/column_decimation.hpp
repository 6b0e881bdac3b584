#pragma once
// Decimation per pixel column, so that a curve of millions of samples costs a few thousand
// segments at any image size and still looks exactly like the full curve.

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace hstsim::render {

/// In decimate_min_max's output: the curve is interrupted here (a NaN or infinite sample).
inline constexpr std::size_t kBreak = std::numeric_limits<std::size_t>::max();

/// The samples worth drawing when [t0, t1] spans `columns` pixel columns: for every column, its
/// first, smallest, largest and last finite samples in time order (M4 aggregation, Jugel et al.,
/// VLDB 2014). The polyline through them lights the same pixels as the polyline through all
/// samples, so a one-sample spike survives. The last sample before t0 and the first after t1 come
/// along so that the curve runs to the plot's edges. `t` is non-decreasing; indices are increasing
/// and are written to `out` (cleared first), with kBreak where non-finite samples cut the curve.
void decimate_min_max(std::span<const double> t, std::span<const double> v, double t0, double t1, int columns,
                      std::vector<std::size_t>& out);

/// The smallest and largest finite value with t in [t0, t1]; empty() when there is none.
struct ValueRange {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  bool empty() const { return !(lo <= hi); }
};
ValueRange finite_range(std::span<const double> t, std::span<const double> v, double t0, double t1);

}  // namespace hstsim::render
