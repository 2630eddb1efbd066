#include "granflow/dem/Particles.hpp"

namespace granflow::dem {

std::size_t Particles::add(double px, double py, double pz, double diameter, bool isFixed) {
  const double m = diameter * diameter * diameter;  // mass of a sphere of diameter 1 is 1
  const double r = 0.5 * diameter;
  const double inertia = 0.4 * m * r * r;
  for (auto* v : {&x, &y, &z}) v->push_back(0.0);
  x.back() = px;
  y.back() = py;
  z.back() = pz;
  for (auto* v : {&vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz}) v->push_back(0.0);
  radius.push_back(r);
  mass.push_back(m);
  invMass.push_back(isFixed ? 0.0 : 1.0 / m);
  invInertia.push_back(isFixed ? 0.0 : 1.0 / inertia);
  if (!body.empty()) body.push_back(-1);
  return x.size() - 1;
}

}  // namespace granflow::dem
