#include "granflow/dem/Bodies.hpp"

#include <stdexcept>

namespace granflow::dem {

std::size_t Bodies::add(Particles& p, const RodShape& shape, const Vector3& c, const Quaternion& orientation) {
  if (x.empty()) firstParticle = p.size();
  if (p.size() != firstParticle + offset.size()) throw std::logic_error("bodies: sub-spheres must be appended contiguously after the base");
  const std::size_t b = x.size();
  x.push_back(c[0]);
  y.push_back(c[1]);
  z.push_back(c[2]);
  vx.push_back(0.0);
  vy.push_back(0.0);
  vz.push_back(0.0);
  q.push_back(orientation);
  L.push_back({0.0, 0.0, 0.0});
  fx.push_back(0.0);
  fy.push_back(0.0);
  fz.push_back(0.0);
  torque.push_back({0.0, 0.0, 0.0});
  mass.push_back(shape.mass);
  invMass.push_back(1.0 / shape.mass);
  inertia.push_back({shape.inertiaAxial, shape.inertiaPerp, shape.inertiaPerp});
  first.push_back(static_cast<std::uint32_t>(p.size()));
  count.push_back(static_cast<std::uint32_t>(shape.spheres));
  for (double cx : shape.centres) {
    const std::size_t i = p.add(0.0, 0.0, 0.0, 2.0 * shape.radius, false);
    if (p.body.size() < p.size()) p.body.resize(p.size(), -1);
    p.body[i] = static_cast<std::int32_t>(b);
    // Contacts see the body's mass (m_eff of the bodies); gravity is shared equally, which puts
    // its resultant at the centre of mass of the symmetric rod.
    p.mass[i] = shape.mass / shape.spheres;
    p.invMass[i] = 1.0 / shape.mass;
    p.invInertia[i] = 0.0;  // spheres do not rotate on their own
    offset.push_back({cx, 0.0, 0.0});
  }
  return b;
}

void Bodies::placeSpheres(std::size_t b, Particles& p, double Lx, double Ly) const {
  // One rotation matrix per body serves the angular velocity and every sphere's offset.
  const RotationMatrix R = rotationMatrix(q[b]);
  const Vector3 w = angularVelocity(R, L[b], inertia[b]);
  for (std::uint32_t k = 0; k < count[b]; ++k) {
    const std::size_t i = first[b] + k;
    const Vector3 r = apply(R, offset[i - firstParticle]);
    double px = x[b] + r[0], py = y[b] + r[1];
    if (Lx > 0.0) px = px >= Lx ? px - Lx : px < 0.0 ? px + Lx : px;
    if (Ly > 0.0) py = py >= Ly ? py - Ly : py < 0.0 ? py + Ly : py;
    p.x[i] = px;
    p.y[i] = py;
    p.z[i] = z[b] + r[2];
    p.vx[i] = vx[b] + w[1] * r[2] - w[2] * r[1];
    p.vy[i] = vy[b] + w[2] * r[0] - w[0] * r[2];
    p.vz[i] = vz[b] + w[0] * r[1] - w[1] * r[0];
    p.wx[i] = w[0];
    p.wy[i] = w[1];
    p.wz[i] = w[2];
  }
}

}  // namespace granflow::dem
