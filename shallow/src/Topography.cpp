#include "granflow/shallow/Topography.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {

SlopeToPlane::SlopeToPlane(double slopeAngleRad, double slopeLength, double transitionRadius,
                           double runoutLength)
    : theta_(slopeAngleRad), s1_(slopeLength), radius_(transitionRadius),
      s2_(slopeLength + transitionRadius * slopeAngleRad), runout_(runoutLength) {
  if (!(slopeAngleRad > 0.0 && slopeAngleRad < std::numbers::pi / 2))
    throw ShallowError("topography: slope angle must be in (0, 90) degrees");
  if (!(slopeLength > 0.0) || !(transitionRadius >= 0.0) || !(runoutLength >= 0.0))
    throw ShallowError("topography: lengths must be > 0 (slope) and >= 0 (radius, runout)");
  z1_ = -s1_ * std::sin(theta_);
  x1_ = s1_ * std::cos(theta_);
  z2_ = z1_ - radius_ * (1.0 - std::cos(theta_));
  x2_ = x1_ + radius_ * std::sin(theta_);
}

double SlopeToPlane::theta(double s) const {
  if (s <= s1_) return theta_;
  if (s >= s2_) return 0.0;
  return theta_ - (s - s1_) / radius_;
}

double SlopeToPlane::elevation(double s) const {
  if (s <= s1_) return -s * std::sin(theta_);
  if (s >= s2_) return z2_;
  // dz/ds = -sin theta(s), theta = theta_s - (s - s1)/R
  return z1_ - radius_ * (std::cos(theta(s)) - std::cos(theta_));
}

double SlopeToPlane::horizontal(double s) const {
  if (s <= s1_) return s * std::cos(theta_);
  if (s >= s2_) return x2_ + (s - s2_);
  return x1_ - radius_ * (std::sin(theta(s)) - std::sin(theta_));
}

double SlopeToPlane::curvature(double s) const {
  return (s > s1_ && s < s2_ && radius_ > 0.0) ? 1.0 / radius_ : 0.0;
}

PolylineProfile::PolylineProfile(const std::vector<double>& x, const std::vector<double>& z)
    : x_(x), z_(z) {
  if (x.size() < 2 || x.size() != z.size())
    throw ShallowError("terrain profile: needs at least 2 (x, z) points");
  s_.push_back(0.0);
  for (std::size_t k = 1; k < x.size(); ++k) {
    const double dx = x[k] - x[k - 1], dz = z[k] - z[k - 1];
    if (!(dx > 0.0)) throw ProfilePointError("terrain profile: x must increase strictly (x = " + std::to_string(x[k]) + " after " +
                                                 std::to_string(x[k - 1]) + ")", k);
    const double th = std::atan2(-dz, dx);
    if (!(std::fabs(th) < std::numbers::pi / 2 * 0.99))
      throw ProfilePointError("terrain profile: the segment to this point is steeper than 89 degrees", k);
    s_.push_back(s_.back() + std::hypot(dx, dz));
    sMid_.push_back(0.5 * (s_[k - 1] + s_[k]));
    thetaMid_.push_back(th);
  }
}

namespace {
// Linear interpolation in sorted nodes, clamped at the ends.
double interp(const std::vector<double>& s, const std::vector<double>& v, double at) {
  if (at <= s.front()) return v.front();
  if (at >= s.back()) return v.back();
  const auto it = std::upper_bound(s.begin(), s.end(), at);
  const std::size_t k = static_cast<std::size_t>(it - s.begin());
  const double w = (at - s[k - 1]) / (s[k] - s[k - 1]);
  return (1.0 - w) * v[k - 1] + w * v[k];
}
}  // namespace

double PolylineProfile::theta(double s) const { return interp(sMid_, thetaMid_, s); }
double PolylineProfile::elevation(double s) const { return interp(s_, z_, s); }
double PolylineProfile::horizontal(double s) const { return interp(s_, x_, s); }
double PolylineProfile::curvature(double s) const {
  if (sMid_.size() < 2 || s <= sMid_.front() || s >= sMid_.back()) return 0.0;
  const auto it = std::upper_bound(sMid_.begin(), sMid_.end(), s);
  const std::size_t k = static_cast<std::size_t>(it - sMid_.begin());
  return -(thetaMid_[k] - thetaMid_[k - 1]) / (sMid_[k] - sMid_[k - 1]);
}

}  // namespace granflow::shallow
