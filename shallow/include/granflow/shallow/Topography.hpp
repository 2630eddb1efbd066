#pragma once
// The bed under the flow, described along its arc length s (m): the local slope angle
// theta(s) (positive downhill in +s), the elevation z(s) and the horizontal distance x(s).
#include <vector>

namespace granflow::shallow {

class Topography {
 public:
  virtual ~Topography() = default;
  virtual double theta(double s) const = 0;       ///< radians
  virtual double elevation(double s) const = 0;   ///< m, z(0) = 0
  virtual double horizontal(double s) const = 0;  ///< m, x(0) = 0
  /// Bed curvature -d theta/ds (1/m): > 0 where the slope flattens (concave), used by the
  /// optional centripetal term.
  virtual double curvature(double s) const = 0;
  virtual double length() const = 0;  ///< arc length of the described bed, m
};

/// A plane slope theta_s of length L1, a circular transition of radius R (theta falling
/// linearly in s from theta_s to 0 over R theta_s), then a horizontal runout plane of length L2.
class SlopeToPlane final : public Topography {
 public:
  /// R may be 0 (a kink). Throws ShallowError on out-of-range values.
  SlopeToPlane(double slopeAngleRad, double slopeLength, double transitionRadius, double runoutLength);
  double theta(double s) const override;
  double elevation(double s) const override;
  double horizontal(double s) const override;
  double curvature(double s) const override;
  double length() const override { return s2_ + runout_; }
  double slopeEnd() const { return s1_; }
  double planeStart() const { return s2_; }

 private:
  double theta_, s1_, radius_, s2_, runout_;
  double z1_, x1_, z2_, x2_;
};

/// A polyline terrain profile given by horizontal x (m, increasing) and elevation z (m).
/// theta is taken at segment midpoints and interpolated linearly in s between them.
class PolylineProfile final : public Topography {
 public:
  PolylineProfile(const std::vector<double>& x, const std::vector<double>& z);
  double theta(double s) const override;
  double elevation(double s) const override;
  double horizontal(double s) const override;
  double curvature(double s) const override;
  double length() const override { return s_.back(); }

 private:
  std::vector<double> s_, x_, z_;       // vertices
  std::vector<double> sMid_, thetaMid_;  // segment midpoints
};

}  // namespace granflow::shallow
