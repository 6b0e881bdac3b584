#pragma once
// Locating, inside one step, the instant the train's position reaches a position where a mode
// starts or a ramp ends (engine/MODEL.md, "Time model"). The caller re-steps the integrator
// from the step's start to a trial end time, so that the instant found is where the integrator
// itself crosses and the state it lands on is the integrator's own.

#include <functional>

namespace hstsim {

/// `past(t)`: how far beyond the boundary [m] the state is that a step from t0 to t reaches
/// (>= 0: at or beyond it); f0 = past(t0) < 0 <= f1 = past(t1), which the caller knows. Returns t in (t0, t1], within
/// `tol` [s] after the crossing, with past(t) >= 0 when the bracket held: the end of the final
/// bracket of TOMS 748 (Alefeld, Potra, Shi; Boost.Math's toms748_solve). The caller checks
/// past() at the result (a position that is not monotone within one step may defeat the bracket).
double locate_crossing(const std::function<double(double)>& past, double t0, double t1, double f0, double f1,
                       double tol);

}  // namespace hstsim
