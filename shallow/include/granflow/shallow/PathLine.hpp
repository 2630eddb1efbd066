#pragma once
// A runout path on the map: a horizontal polyline from the release down to the runout (a user's
// thalweg, e.g. AvaFrame's AIMEC path, or the steepest-descent line from the release). A point
// is placed along it by its nearest point on the polyline: along(x, y) is that point's
// horizontal arc length from the first vertex (m).
#include <array>
#include <vector>

#include "granflow/shallow/Surface.hpp"

namespace granflow::shallow {

class PathLine {
 public:
  /// At least two vertices, consecutive ones distinct.
  explicit PathLine(std::vector<std::array<double, 2>> vertices);
  double along(double x, double y) const;
  /// Distance of (x, y) from the polyline (m).
  double distance(double x, double y) const;
  double length() const { return cumulative_.back(); }
  /// The point at arc length s (clamped to the line).
  std::array<double, 2> point(double s) const;
  const std::vector<std::array<double, 2>>& vertices() const { return v_; }

 private:
  // Nearest point: its arc length and squared distance.
  void nearest(double x, double y, double& s, double& d2) const;
  std::vector<std::array<double, 2>> v_;
  std::vector<double> cumulative_;
};

/// The steepest-descent line of `surface` from (x, y): steps of `step` m (horizontal) down
/// -grad b, until the slope falls below `minSlope` (tan), the bed rises, the path leaves the
/// domain (Surface::inside) or reaches `maxLength`.
PathLine steepestDescentPath(const Surface& surface, double x, double y, double step, double maxLength,
                             double minSlope = 0.01);

}  // namespace granflow::shallow
