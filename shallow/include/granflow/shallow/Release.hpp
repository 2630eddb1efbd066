#pragma once
// Initial releases as exact cell averages.
#include <vector>

#include "granflow/shallow/Mesh.hpp"

namespace granflow::shallow {

struct Release {
  enum class Shape { Cap, Box };
  Shape shape = Shape::Cap;
  double volume = 1.0;    ///< per unit width, m^2
  double center = 10.0;   ///< m along s (cap: centre; box: centre too)
  double length = 4.0;    ///< m (cap: 2 l; box: its length)
  /// Savage-Hutter (1989) cap: h = (3V/4l)(1 - xi^2), xi = (s - s_c)/l; box: V/length.
  double depthAt(double s) const;
  double maxDepth() const;
};

/// State vector (h, q = 0, V_out = 0) of size 2 n + 1 with exact cell averages of the release.
/// Throws ShallowError if the release does not lie inside the mesh.
std::vector<double> releaseState(const Mesh& mesh, const Release& release);

}  // namespace granflow::shallow
