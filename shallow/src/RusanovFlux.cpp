#include <algorithm>
#include <cmath>

#include "granflow/shallow/RiemannSolver.hpp"

namespace granflow::shallow {

FaceFlux rusanovFlux(const FaceState& l, const FaceState& r, const FluxParameters& p) {
  if (l.h <= 0.0 && r.h <= 0.0) return {};
  const double a = std::max(std::fabs(p.alpha * l.u) + soundSpeed(l, p),
                            std::fabs(p.alpha * r.u) + soundSpeed(r, p));
  const FaceFlux fl = physicalFlux(l, p), fr = physicalFlux(r, p);
  return {0.5 * (fl.mass + fr.mass) - 0.5 * a * (r.h - l.h),
          0.5 * (fl.momentum + fr.momentum) - 0.5 * a * (r.h * r.u - l.h * l.u),
          0.5 * (fl.transverse + fr.transverse) - 0.5 * a * (r.h * r.v - l.h * l.v)};
}

}  // namespace granflow::shallow
