#include "granflow/shallow/Surface.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {

double SurfacePoint::secTheta() const { return std::sqrt(1.0 + bx * bx + by * by); }

double SurfaceFrame::xi(double x, double y) const {
  return (x - x0) * std::cos(azimuth) + (y - y0) * std::sin(azimuth);
}
double SurfaceFrame::eta(double x, double y) const {
  return -(x - x0) * std::sin(azimuth) + (y - y0) * std::cos(azimuth);
}
double SurfaceFrame::x(double xiv, double etav) const {
  return x0 + xiv * std::cos(azimuth) - etav * std::sin(azimuth);
}
double SurfaceFrame::y(double xiv, double etav) const {
  return y0 + xiv * std::sin(azimuth) + etav * std::cos(azimuth);
}

SurfacePoint SurfaceFrame::compose(double p, double dp, double ddp, double q, double dq, double ddq) const {
  // d xi/dx = cos, d xi/dy = sin; d eta/dx = -sin, d eta/dy = cos.
  const double c = std::cos(azimuth), s = std::sin(azimuth);
  SurfacePoint r;
  r.b = p + q;
  r.bx = dp * c - dq * s;
  r.by = dp * s + dq * c;
  r.bxx = ddp * c * c + ddq * s * s;
  r.bxy = (ddp - ddq) * c * s;
  r.byy = ddp * s * s + ddq * c * c;
  return r;
}

namespace {
void requireAngle(double a) {
  if (!(a >= 0.0 && a < 1.5)) throw ShallowError("surface: slope angle must be in [0, 86) degrees");
}
}  // namespace

InclinedPlaneSurface::InclinedPlaneSurface(double slopeRad, double xiBreak, double transitionRadius,
                                           const SurfaceFrame& frame)
    : theta_(slopeRad), xiBreak_(xiBreak), radius_(transitionRadius), frame_(frame) {
  requireAngle(slopeRad);
  if (!(transitionRadius >= 0.0) || !std::isfinite(transitionRadius))
    throw ShallowError("surface: transition radius must be >= 0");
  if (std::isnan(xiBreak)) throw ShallowError("surface: slope break must be a number");
  xiFlat_ = xiBreak_ + radius_ * std::sin(theta_);
}

void InclinedPlaneSurface::profile(double xi, double& p, double& dp, double& ddp) const {
  const double t = std::tan(theta_);
  if (xi <= xiBreak_) {
    p = -t * xi;
    dp = -t;
    ddp = 0.0;
    return;
  }
  // Circle of radius R tangent to the slope at xiBreak and to the flat at xiFlat.
  const double zBreak = -t * xiBreak_;
  // Centre at (xiFlat, zc) with zc = z_flat + R; the slope point at xiBreak has
  // z = zc - R cos(theta), so z_flat = zBreak + R cos(theta) - R.
  const double zf = zBreak + radius_ * std::cos(theta_) - radius_;
  if (xi >= xiFlat_) {
    p = zf;
    dp = 0.0;
    ddp = 0.0;
    return;
  }
  const double d = xi - xiFlat_;
  const double root = std::sqrt(radius_ * radius_ - d * d);
  p = zf + radius_ - root;
  dp = d / root;
  ddp = radius_ * radius_ / (root * root * root);
}

SurfacePoint InclinedPlaneSurface::at(double x, double y) const {
  double p, dp, ddp;
  profile(frame_.xi(x, y), p, dp, ddp);
  return frame_.compose(p, dp, ddp, 0.0, 0.0, 0.0);
}

std::string InclinedPlaneSurface::describe() const {
  std::ostringstream o;
  o << "inclined plane at " << theta_ * 180.0 / M_PI << " deg";
  if (std::isfinite(xiBreak_)) o << ", runout plane from xi = " << xiBreak_ << " m (transition radius " << radius_ << " m)";
  o << ", fall line at " << frame_.azimuth * 180.0 / M_PI << " deg to the grid x axis";
  return o.str();
}

ParabolicChuteSurface::ParabolicChuteSurface(double drop, double length, double channelRadius,
                                             const SurfaceFrame& frame)
    : drop_(drop), length_(length), channelRadius_(channelRadius), frame_(frame) {
  if (!(drop > 0.0) || !(length > 0.0) || !std::isfinite(drop) || !std::isfinite(length))
    throw ShallowError("surface: parabolic chute needs drop > 0 and length > 0");
  if (!(channelRadius > 0.0)) throw ShallowError("surface: channel radius must be > 0 (infinity: no channel)");
  requireAngle(std::atan(2.0 * drop / length));
}

SurfacePoint ParabolicChuteSurface::at(double x, double y) const {
  const double xi = frame_.xi(x, y), eta = frame_.eta(x, y);
  double p, dp, ddp;
  if (xi < 0.0) {
    dp = -2.0 * drop_ / length_;
    p = drop_ + dp * xi;
    ddp = 0.0;
  } else if (xi < length_) {
    const double r = 1.0 - xi / length_;
    p = drop_ * r * r;
    dp = -2.0 * drop_ * r / length_;
    ddp = 2.0 * drop_ / (length_ * length_);
  } else {
    p = dp = ddp = 0.0;
  }
  const double k = std::isfinite(channelRadius_) ? 1.0 / channelRadius_ : 0.0;
  return frame_.compose(p, dp, ddp, 0.5 * k * eta * eta, k * eta, k);
}

std::string ParabolicChuteSurface::describe() const {
  std::ostringstream o;
  o << "parabolic chute, drop " << drop_ << " m over " << length_ << " m";
  if (std::isfinite(channelRadius_)) o << ", channel radius " << channelRadius_ << " m";
  o << ", fall line at " << frame_.azimuth * 180.0 / M_PI << " deg to the grid x axis";
  return o.str();
}

BowlSurface::BowlSurface(double radiusX, double radiusY, const SurfaceFrame& frame)
    : rx_(radiusX), ry_(radiusY), frame_(frame) {
  if (!(radiusX > 0.0) || !(radiusY > 0.0)) throw ShallowError("surface: bowl radii must be > 0");
}

SurfacePoint BowlSurface::at(double x, double y) const {
  const double xi = frame_.xi(x, y), eta = frame_.eta(x, y);
  const double kx = std::isfinite(rx_) ? 1.0 / rx_ : 0.0, ky = std::isfinite(ry_) ? 1.0 / ry_ : 0.0;
  return frame_.compose(0.5 * kx * xi * xi, kx * xi, kx, 0.5 * ky * eta * eta, ky * eta, ky);
}

std::string BowlSurface::describe() const {
  std::ostringstream o;
  o << "elliptic bowl, radii of curvature " << rx_ << " m and " << ry_ << " m, axes at "
    << frame_.azimuth * 180.0 / M_PI << " deg to the grid";
  return o.str();
}

}  // namespace granflow::shallow
