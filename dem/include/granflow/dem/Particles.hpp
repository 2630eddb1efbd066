#pragma once
// Spheres as a structure of arrays. Fixed particles (the rough base) have inverse mass and
// inverse inertia 0: the integrator never moves them and the contact law sees the moving
// body's own mass against them (m_eff = m).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granflow::dem {

struct Particles {
  std::vector<double> x, y, z;       ///< position, d
  std::vector<double> vx, vy, vz;    ///< velocity, sqrt(g d)
  std::vector<double> wx, wy, wz;    ///< angular velocity, 1/tau
  std::vector<double> fx, fy, fz;    ///< force, m g
  std::vector<double> tx, ty, tz;    ///< torque, m g d
  std::vector<double> radius;        ///< d
  std::vector<double> mass, invMass, invInertia;
  /// Body of each particle for clump scenes (-1: a free sphere or the base); empty for a
  /// scene of spheres, which then pays nothing for bodies.
  std::vector<std::int32_t> body;
  std::size_t size() const { return x.size(); }
  /// Adds a sphere of diameter `diameter` (density such that a sphere of diameter 1 has mass 1).
  std::size_t add(double px, double py, double pz, double diameter, bool fixed);
  bool fixed(std::size_t i) const { return invMass[i] == 0.0; }
  /// Both in the same body (never in contact with each other).
  bool sameBody(std::size_t i, std::size_t j) const { return !body.empty() && body[i] >= 0 && body[i] == body[j]; }
};

}  // namespace granflow::dem
