#include <algorithm>

#include "granflow/shallow/RiemannSolver.hpp"

namespace granflow::shallow {

FaceFlux hllFlux(const FaceState& l, const FaceState& r, const FluxParameters& p) {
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

}  // namespace granflow::shallow
