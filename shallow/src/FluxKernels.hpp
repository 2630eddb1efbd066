#pragma once
// The approximate Riemann solvers as inline kernels, so a face loop that knows its solver
// compiles it in (through RiemannSolver's function pointer every face paid a call and the
// transverse flux that a 1-D state never has). hllFlux and rusanovFlux are these kernels.
#include <algorithm>
#include <cmath>

#include "granflow/shallow/RiemannSolver.hpp"

namespace granflow::shallow::kernels {

inline FaceFlux hll(const FaceState& l, const FaceState& r, const FluxParameters& p) {
  if (l.h <= 0.0 && r.h <= 0.0) return {};
  const double cl = soundSpeed(l, p), cr = soundSpeed(r, p);
  double sl, sr;
  if (r.h <= 0.0) {  // front running into a dry bed: exact speeds of the dam-break rarefaction
    sl = p.alpha * l.u - cl;
    sr = p.alpha * l.u + 2.0 * cl;
  } else if (l.h <= 0.0) {
    sl = p.alpha * r.u - 2.0 * cr;
    sr = p.alpha * r.u + cr;
  } else {
    sl = std::min(p.alpha * l.u - cl, p.alpha * r.u - cr);
    sr = std::max(p.alpha * l.u + cl, p.alpha * r.u + cr);
  }
  const FaceFlux fl = physicalFlux(l, p), fr = physicalFlux(r, p);
  if (sl >= 0.0) return fl;
  if (sr <= 0.0) return fr;
  const double inv = 1.0 / (sr - sl);
  return {(sr * fl.mass - sl * fr.mass + sl * sr * (r.h - l.h)) * inv,
          (sr * fl.momentum - sl * fr.momentum + sl * sr * (r.h * r.u - l.h * l.u)) * inv,
          (sr * fl.transverse - sl * fr.transverse + sl * sr * (r.h * r.v - l.h * l.v)) * inv};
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
