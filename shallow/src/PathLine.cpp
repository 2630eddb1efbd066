#include "granflow/shallow/PathLine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {

PathLine::PathLine(std::vector<std::array<double, 2>> vertices) {
  for (const auto& p : vertices) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) throw ShallowError("path: a vertex is not finite");
    if (!v_.empty() && p[0] == v_.back()[0] && p[1] == v_.back()[1]) continue;  // repeated vertex
    v_.push_back(p);
  }
  if (v_.size() < 2) throw ShallowError("path: needs at least two distinct vertices");
  cumulative_.assign(v_.size(), 0.0);
  for (std::size_t k = 1; k < v_.size(); ++k)
    cumulative_[k] = cumulative_[k - 1] + std::hypot(v_[k][0] - v_[k - 1][0], v_[k][1] - v_[k - 1][1]);
}

void PathLine::nearest(double x, double y, double& s, double& d2) const {
  d2 = std::numeric_limits<double>::infinity();
  s = 0.0;
  for (std::size_t k = 0; k + 1 < v_.size(); ++k) {
    const double ax = v_[k][0], ay = v_[k][1], bx = v_[k + 1][0] - ax, by = v_[k + 1][1] - ay;
    const double len2 = bx * bx + by * by;
    const double t = std::clamp(((x - ax) * bx + (y - ay) * by) / len2, 0.0, 1.0);
    const double ex = ax + t * bx - x, ey = ay + t * by - y;
    const double e2 = ex * ex + ey * ey;
    if (e2 < d2) {
      d2 = e2;
      s = cumulative_[k] + t * std::sqrt(len2);
    }
  }
}

double PathLine::along(double x, double y) const {
  double s, d2;
  nearest(x, y, s, d2);
  return s;
}

double PathLine::distance(double x, double y) const {
  double s, d2;
  nearest(x, y, s, d2);
  return std::sqrt(d2);
}

std::array<double, 2> PathLine::point(double s) const {
  if (s <= 0.0) return v_.front();
  if (s >= length()) return v_.back();
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin()) - 1;
  const double t = (s - cumulative_[k]) / (cumulative_[k + 1] - cumulative_[k]);
  return {v_[k][0] + t * (v_[k + 1][0] - v_[k][0]), v_[k][1] + t * (v_[k + 1][1] - v_[k][1])};
}

PathLine steepestDescentPath(const Surface& surface, double x, double y, double step, double maxLength, double minSlope) {
  if (!(step > 0.0) || !(maxLength > step)) throw ShallowError("steepest descent: needs 0 < step < max length");
  std::vector<std::array<double, 2>> v{{x, y}};
  double z = surface.at(x, y).b;
  for (double s = 0.0; s < maxLength; s += step) {
    const SurfacePoint p = surface.at(x, y);
    const double g = std::hypot(p.bx, p.by);
    if (g < minSlope) break;
    const double nx = x - step * p.bx / g, ny = y - step * p.by / g;
    if (!surface.inside(nx, ny)) break;
    const double nz = surface.at(nx, ny).b;
    if (nz > z) break;
    x = nx;
    y = ny;
    z = nz;
    v.push_back({x, y});
  }
  if (v.size() < 2) throw ShallowError("steepest descent: the bed does not fall from the start point");
  return PathLine(std::move(v));
}

}  // namespace granflow::shallow
