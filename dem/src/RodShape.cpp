#include "granflow/dem/RodShape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace granflow::dem {
namespace {

constexpr double kPi = std::numbers::pi;

// Squared disc radius of the union at x (the largest of the spheres' squared radii there).
double rho2(const std::vector<double>& c, double r, double x) {
  double best = 0.0;
  for (double ci : c) best = std::max(best, r * r - (x - ci) * (x - ci));
  return best;
}

}  // namespace

int defaultSphereCount(double ar) { return ar <= 1.0 ? 1 : 1 + static_cast<int>(std::ceil(2.0 * (ar - 1.0) - 1e-12)); }

double unionVolume(int P, double r, double s) {
  return P * 4.0 / 3.0 * kPi * r * r * r - (P - 1) * kPi * (4.0 * r + s) * (2.0 * r - s) * (2.0 * r - s) / 12.0;
}

RodShape makeRodShape(double ar, std::optional<int> spheres) {
  if (!(ar >= 1.0)) throw std::invalid_argument("rod shape: the aspect ratio must be >= 1");
  RodShape sh;
  sh.aspectRatio = ar;
  sh.spheres = spheres ? *spheres : defaultSphereCount(ar);
  if (ar == 1.0) sh.spheres = 1;
  if (ar > 1.0 && sh.spheres < 2) throw std::invalid_argument("rod shape: AR > 1 needs at least 2 spheres");
  const int P = sh.spheres;
  // s / r from the aspect ratio; the volume scales as r^3 at fixed s / r.
  const double sigma = P > 1 ? 2.0 * (ar - 1.0) / (P - 1) : 0.0;
  if (sigma >= 2.0)
    throw std::invalid_argument("rod shape: " + std::to_string(P) + " spheres cannot make AR = " + std::to_string(ar) +
                                " (spacing s = " + std::to_string(sigma / 2.0) + " * 2r must stay below 2r)");
  const double unitVolume = unionVolume(P, 1.0, sigma);
  sh.radius = std::cbrt(kPi / 6.0 / unitVolume);
  sh.spacing = sigma * sh.radius;
  sh.length = 2.0 * sh.radius + (P - 1) * sh.spacing;
  sh.volume = unionVolume(P, sh.radius, sh.spacing);
  const double density = 6.0 / kPi;
  sh.mass = density * sh.volume;
  sh.convexity = 1.0 - sh.spacing * sh.spacing / (12.0 * sh.radius * sh.radius);
  for (int i = 0; i < P; ++i) sh.centres.push_back((i - 0.5 * (P - 1)) * sh.spacing);
  // Pieces between the lens planes (midway between neighbouring centres).
  std::vector<double> cuts{-0.5 * sh.length};
  for (int i = 0; i + 1 < P; ++i) cuts.push_back(0.5 * (sh.centres[static_cast<std::size_t>(i)] + sh.centres[static_cast<std::size_t>(i + 1)]));
  cuts.push_back(0.5 * sh.length);
  static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891};
  double axial = 0.0, perp = 0.0, volume = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1], half = 0.5 * (b - a), mid = 0.5 * (a + b);
    for (int q = 0; q < 5; ++q) {
      const double x = mid + half * gx[q], w = half * gw[q], p2 = rho2(sh.centres, sh.radius, x);
      volume += w * kPi * p2;
      axial += w * 0.5 * kPi * p2 * p2;
      perp += w * (0.25 * kPi * p2 * p2 + kPi * p2 * x * x);
    }
  }
  sh.inertiaAxial = density * axial;
  sh.inertiaPerp = density * perp;
  // The slice integral and the closed-form volume agree to round-off (a self-check).
  if (std::fabs(volume - sh.volume) > 1e-9 * sh.volume) throw std::logic_error("rod shape: slice volume disagrees with the union formula");
  return sh;
}

}  // namespace granflow::dem
