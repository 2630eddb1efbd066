#pragma once
// The approximate Riemann solvers as inline kernels, so a face loop that knows its solver
// compiles it in (through RiemannSolver's function pointer every face paid a call and the
// transverse flux that a 1-D state never has). hllFlux and rusanovFlux are these kernels.
#include <algorithm>
#include <cmath>

#include "granflow/shallow/RiemannSolver.hpp"

namespace granflow::shallow::kernels {

inline FaceFlux hll(const FaceState& l, const FaceState& r, const FluxParameters& p) {
  // Every candidate is computed and the result selected (no branches), so that a loop over
  // faces vectorises; the selected value is computed by the same operations as a branch would.
  const bool lDry = l.h <= 0.0, rDry = r.h <= 0.0;
  const double cl = soundSpeed(l, p), cr = soundSpeed(r, p);
  const double al = p.alpha * l.u, ar = p.alpha * r.u;
  // Davis estimates; next to a dry bed, the exact speeds of the dam-break rarefaction.
  const double sl = rDry ? al - cl : lDry ? ar - 2.0 * cr : std::min(al - cl, ar - cr);
  const double sr = rDry ? al + 2.0 * cl : lDry ? ar + cr : std::max(al + cl, ar + cr);
  const FaceFlux fl = physicalFlux(l, p), fr = physicalFlux(r, p);
  const double inv = 1.0 / (sr - sl);  // not used where sr = sl (both sides dry)
  auto pick = [&](double fromLeft, double fromRight, double jump) {
    const double star = (sr * fromLeft - sl * fromRight + sl * sr * jump) * inv;
    return lDry && rDry ? 0.0 : sl >= 0.0 ? fromLeft : sr <= 0.0 ? fromRight : star;
  };
  return {pick(fl.mass, fr.mass, r.h - l.h), pick(fl.momentum, fr.momentum, r.h * r.u - l.h * l.u),
          pick(fl.transverse, fr.transverse, r.h * r.v - l.h * l.v)};
}

inline FaceFlux rusanov(const FaceState& l, const FaceState& r, const FluxParameters& p) {
  if (l.h <= 0.0 && r.h <= 0.0) return {};
  const double a = std::max(std::fabs(p.alpha * l.u) + soundSpeed(l, p),
                            std::fabs(p.alpha * r.u) + soundSpeed(r, p));
  const FaceFlux fl = physicalFlux(l, p), fr = physicalFlux(r, p);
  return {0.5 * (fl.mass + fr.mass) - 0.5 * a * (r.h - l.h),
          0.5 * (fl.momentum + fr.momentum) - 0.5 * a * (r.h * r.u - l.h * l.u),
          0.5 * (fl.transverse + fr.transverse) - 0.5 * a * (r.h * r.v - l.h * l.v)};
}

/// Calls body with the solver as a functor the compiler can inline (the two built-in
/// solvers), or as the pointer itself.
template <class Body>
inline void withRiemannSolver(RiemannSolver solver, Body body) {
  if (solver == hllFlux) {
    body([](const FaceState& l, const FaceState& r, const FluxParameters& p) { return hll(l, r, p); });
  } else if (solver == rusanovFlux) {
    body([](const FaceState& l, const FaceState& r, const FluxParameters& p) { return rusanov(l, r, p); });
  } else {
    body(solver);
  }
}

}  // namespace granflow::shallow::kernels
