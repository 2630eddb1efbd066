#pragma once
// Rod-like clumps of docs/physics.md §2: P equal, collinear, overlapping spheres of radius r,
// centres s apart along the body x axis, major axis l_a = 2r + (P - 1) s = AR * 2r, and union
// volume equal to a sphere of diameter d = 1 (so the mass is 1 at the density of a unit
// sphere of mass 1):
//   P = 1 + ceil(2 (AR - 1)) unless overridden (s < 2r enforced),
//   s = 2 r (AR - 1) / (P - 1),
//   V = P (4/3) pi r^3 - (P - 1) pi (4 r + s)(2 r - s)^2 / 12    (only neighbour lenses overlap),
//   C_x = 1 - s^2 / (12 r^2)                                       (paper Eq. 8).
// Mass, centre and inertia are those of the union, an axisymmetric solid with disc radius
// rho(x) = max_i sqrt(r^2 - (x - c_i)^2): I_axial = int rho_m (pi/2) rho^4 dx,
// I_perp = int rho_m (pi/4 rho^4 + pi rho^2 x^2) dx, integrated exactly (rho^2 is a polynomial
// on each piece between the lens planes, so Gauss-Legendre of 5 points is exact per piece).
#include <optional>
#include <vector>

namespace granflow::dem {

struct RodShape {
  double aspectRatio = 1.0;
  int spheres = 1;          ///< P
  double radius = 0.5;      ///< r of each sphere, d
  double spacing = 0.0;     ///< s, d
  double length = 1.0;      ///< l_a, d
  double volume = 0.0;      ///< union volume (pi/6 by construction)
  double mass = 1.0;        ///< m (density 6/pi)
  double inertiaAxial = 0.0, inertiaPerp = 0.0;  ///< about the centre of mass, m d^2
  double convexity = 1.0;   ///< C_x
  std::vector<double> centres;  ///< sphere centres along the body x axis, from the centre of mass
};

/// The P rule for an aspect ratio (1 for AR = 1).
int defaultSphereCount(double aspectRatio);

/// Builds the shape; throws std::invalid_argument for AR < 1, P < 2 with AR > 1, or s >= 2r.
RodShape makeRodShape(double aspectRatio, std::optional<int> spheres = std::nullopt);

/// Exact union volume of P collinear spheres of radius r spaced s <= 2r apart.
double unionVolume(int spheres, double radius, double spacing);

}  // namespace granflow::dem
