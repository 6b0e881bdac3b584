#include "engine/core/crossing_search.hpp"

#include <cmath>
#include <cstdint>

#include <boost/math/policies/policy.hpp>
#include <boost/math/tools/toms748_solve.hpp>

namespace hstsim {

double locate_crossing(const std::function<double(double)>& past, double t0, double t1, double f0, double f1,
                       double tol) {
  using namespace boost::math::policies;
  // No exceptions out of the engine: a bracket that does not hold (NaN, a position that turns
  // back within the step) gives some t in [t0, t1], which the caller verifies.
  using Quiet = policy<domain_error<ignore_error>, evaluation_error<ignore_error>, overflow_error<ignore_error>>;
  if (!(f0 < 0.0) || !(f1 >= 0.0)) return t1;
  std::uintmax_t max_iter = 100;
  const auto done = [tol](double a, double b) { return std::abs(b - a) <= tol; };
  const auto bracket = boost::math::tools::toms748_solve(past, t0, t1, f0, f1, done, max_iter, Quiet());
  return bracket.second;
}

}  // namespace hstsim
