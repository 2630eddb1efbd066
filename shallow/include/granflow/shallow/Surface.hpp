#pragma once
// The bed of a 2-D run: an elevation z = b(x, y) over the horizontal plane (m), with its
// gradient and Hessian, which the 2-D model needs at cell centres (docs/shallow-2d.md):
//   cos(theta) = 1 / sqrt(1 + |grad b|^2),  metric G = I + grad b grad b^T,
//   curvature of a path with horizontal velocity u: u^T Hess(b) u.
// Analytic surfaces give exact derivatives; each is described in its own coordinates
// (xi down the fall line, eta across it) turned by `azimuth` against the grid axes, so that a
// test can run the same physics at any angle to the grid.
#include <memory>
#include <string>

namespace granflow::shallow {

struct SurfacePoint {
  double b = 0.0;                       ///< elevation, m
  double bx = 0.0, by = 0.0;            ///< gradient
  double bxx = 0.0, bxy = 0.0, byy = 0.0;  ///< Hessian, 1/m
  /// 1 / cos(theta) = sqrt(1 + |grad b|^2): a normal thickness h is h / cos(theta) of vertical extent.
  double secTheta() const;
};

class Surface {
 public:
  virtual ~Surface() = default;
  virtual SurfacePoint at(double x, double y) const = 0;
  /// Whether (x, y) belongs to the domain: false where a DEM has no data. Material reaching a
  /// cell outside leaves the run there (an outflow boundary, OutflowBoundary::Outside).
  virtual bool inside(double /*x*/, double /*y*/) const { return true; }
  /// One line for reports and output files.
  virtual std::string describe() const = 0;
};

/// Rotation of surface coordinates (xi along the fall line, eta across) against the grid:
/// xi = (x - x0) cos(phi) + (y - y0) sin(phi),  eta = -(x - x0) sin(phi) + (y - y0) cos(phi).
struct SurfaceFrame {
  double azimuth = 0.0;  ///< radians: the fall line's angle to the grid x axis
  double x0 = 0.0, y0 = 0.0;
  double xi(double x, double y) const;
  double eta(double x, double y) const;
  double x(double xi, double eta) const;
  double y(double xi, double eta) const;
  /// b(x, y) = P(xi) + Q(eta) with P, P', P'' and Q, Q', Q'' given: the chain rule.
  SurfacePoint compose(double p, double dp, double ddp, double q, double dq, double ddq) const;
};

/// An inclined plane at slope angle theta down +xi, a circular transition of horizontal-plane
/// radius R (0: a kink) starting at xi = xiBreak, then a horizontal runout plane. With
/// xiBreak = +infinity, a plane. Elevation 0 at xi = 0. Mirrors the 1-D SlopeToPlane.
class InclinedPlaneSurface final : public Surface {
 public:
  InclinedPlaneSurface(double slopeRad, double xiBreak, double transitionRadius, const SurfaceFrame& frame);
  SurfacePoint at(double x, double y) const override;
  std::string describe() const override;
  /// The along-slope profile P(xi) and its derivatives.
  void profile(double xi, double& p, double& dp, double& ddp) const;
  const SurfaceFrame& frame() const { return frame_; }
  double slope() const { return theta_; }

 private:
  double theta_, xiBreak_, radius_, xiFlat_;
  SurfaceFrame frame_;
};

/// A parabolic chute: along the fall line b = drop (1 - xi/L)^2 for 0 <= xi <= L (the slope
/// at the top is atan(2 drop / L), flattening smoothly to the horizontal at xi = L), flat
/// beyond, and (xi < 0) the plane continuing the top's slope; across it a parabolic channel
/// b += eta^2 / (2 r) of radius of curvature r at its axis (r = infinity: no channel).
class ParabolicChuteSurface final : public Surface {
 public:
  ParabolicChuteSurface(double drop, double length, double channelRadius, const SurfaceFrame& frame);
  SurfacePoint at(double x, double y) const override;
  std::string describe() const override;

 private:
  double drop_, length_, channelRadius_;
  SurfaceFrame frame_;
};

/// An elliptic paraboloid bowl b = xi^2 / (2 rx) + eta^2 / (2 ry), lowest at the frame origin.
class BowlSurface final : public Surface {
 public:
  BowlSurface(double radiusX, double radiusY, const SurfaceFrame& frame);
  SurfacePoint at(double x, double y) const override;
  std::string describe() const override;

 private:
  double rx_, ry_;
  SurfaceFrame frame_;
};

}  // namespace granflow::shallow
