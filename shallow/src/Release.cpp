#include "granflow/shallow/Release.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {

double Release::depthAt(double s) const {
  const double l = 0.5 * length;
  if (shape == Shape::Box) return std::fabs(s - center) <= l ? volume / length : 0.0;
  const double xi = (s - center) / l;
  return std::fabs(xi) < 1.0 ? 0.75 * volume / l * (1.0 - xi * xi) : 0.0;
}

double Release::maxDepth() const {
  return shape == Shape::Box ? volume / length : 0.75 * volume / (0.5 * length);
}

std::vector<double> releaseState(const Mesh& mesh, const Release& r) {
  if (!(r.volume > 0.0) || !(r.length > 0.0)) throw ShallowError("release: volume and length must be > 0");
  const double l = 0.5 * r.length;
  if (r.center - l < mesh.s0 || r.center + l > mesh.s0 + mesh.length())
    throw ShallowError("release: it extends beyond the topography");
  std::vector<double> U(static_cast<std::size_t>(2 * mesh.cells + 1), 0.0);
  for (int i = 0; i < mesh.cells; ++i) {
    const double a = std::max(mesh.face(i), r.center - l), b = std::min(mesh.face(i + 1), r.center + l);
    if (b <= a) continue;
    double integral = 0.0;
    if (r.shape == Release::Shape::Box) {
      integral = (b - a) * r.volume / r.length;
    } else {
      const double xa = (a - r.center) / l, xb = (b - r.center) / l;
      integral = 0.75 * r.volume / l * l * ((xb - xb * xb * xb / 3.0) - (xa - xa * xa * xa / 3.0));
    }
    U[static_cast<std::size_t>(i)] = integral / mesh.ds;
  }
  return U;
}

}  // namespace granflow::shallow
