#include "granflow/dem/RigidRotation.hpp"

#include <cmath>

namespace granflow::dem {
namespace {

// Quaternion product a * b.
Quaternion mul(const Quaternion& a, const Quaternion& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
Quaternion conj(const Quaternion& a) { return {a[0], -a[1], -a[2], -a[3]}; }

// The permutation P_k of NO_SQUISH: P_k q = q * e_k (e_k the k-th unit pure quaternion).
Quaternion permute(int k, const Quaternion& q) {
  switch (k) {
    case 1: return {-q[1], q[0], q[3], -q[2]};
    case 2: return {-q[2], -q[3], q[0], q[1]};
    default: return {-q[3], q[2], -q[1], q[0]};
  }
}

// sin and cos. A step turns a body by |w| dt ~ 1e-3 rad or less, where the Taylor series to
// x^7 (sin) and x^8 (cos) is exact to round-off (next terms below 1e-22 relative for |x| <
// 0.02) and several times cheaper than libm's sincos, which took a fifth of a rod step.
inline void sinCos(double x, double& s, double& c) {
  if (std::fabs(x) < 0.02) {
    // Reciprocals as constants: x / 6.0 would stay a division (not exact, so not rewritten).
    constexpr double k6 = 1.0 / 6.0, k20 = 1.0 / 20.0, k42 = 1.0 / 42.0, k12 = 1.0 / 12.0, k30 = 1.0 / 30.0, k56 = 1.0 / 56.0;
    const double x2 = x * x;
    s = x * (1.0 - x2 * k6 * (1.0 - x2 * k20 * (1.0 - x2 * k42)));
    c = 1.0 - 0.5 * x2 * (1.0 - x2 * k12 * (1.0 - x2 * k30 * (1.0 - x2 * k56)));
    return;
  }
  s = std::sin(x);
  c = std::cos(x);
}

// Exact free rotation about body axis k for time dt.
// quarterInvInertia = 1 / (4 I_k) (0 for a zero moment), formed once per step: a division
// here would sit on the five sub-rotations' chain of dependent operations.
void rotateAbout(int k, Quaternion& p, Quaternion& q, double quarterInvInertia, double dt) {
  const Quaternion kq = permute(k, q), kp = permute(k, p);
  const double phi = (p[0] * kq[0] + p[1] * kq[1] + p[2] * kq[2] + p[3] * kq[3]) * quarterInvInertia;
  double c, s;
  sinCos(dt * phi, s, c);
  for (int i = 0; i < 4; ++i) {
    const double pi = c * p[static_cast<std::size_t>(i)] + s * kp[static_cast<std::size_t>(i)];
    const double qi = c * q[static_cast<std::size_t>(i)] + s * kq[static_cast<std::size_t>(i)];
    p[static_cast<std::size_t>(i)] = pi;
    q[static_cast<std::size_t>(i)] = qi;
  }
}

}  // namespace

RotationMatrix rotationMatrix(const Quaternion& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)},
           {2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)},
           {2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)}}};
}

Vector3 rotateToSpace(const Quaternion& q, const Vector3& b) {
  const Quaternion r = mul(mul(q, {0.0, b[0], b[1], b[2]}), conj(q));
  return {r[1], r[2], r[3]};
}

Vector3 rotateToBody(const Quaternion& q, const Vector3& v) {
  const Quaternion r = mul(mul(conj(q), {0.0, v[0], v[1], v[2]}), q);
  return {r[1], r[2], r[3]};
}

void freeRotation(Quaternion& q, Vector3& L, const Vector3& inertia, double dt) {
  const Vector3 Lb = rotateToBody(q, L);
  // Conjugate momentum p = 2 q (0, L_body).
  Quaternion p = mul(q, {0.0, Lb[0], Lb[1], Lb[2]});
  for (double& v : p) v *= 2.0;
  auto quarterInv = [](double I) { return I > 0.0 ? 0.25 / I : 0.0; };
  const double c1 = quarterInv(inertia[0]), c2 = quarterInv(inertia[1]), c3 = quarterInv(inertia[2]);
  rotateAbout(3, p, q, c3, 0.5 * dt);
  rotateAbout(2, p, q, c2, 0.5 * dt);
  rotateAbout(1, p, q, c1, dt);
  rotateAbout(2, p, q, c2, 0.5 * dt);
  rotateAbout(3, p, q, c3, 0.5 * dt);
  // Renormalise against round-off drift only (each rotation keeps |q| exactly).
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& v : q) v /= n;
  const Quaternion lb = mul(conj(q), p);  // (0, 2 L_body)
  L = rotateToSpace(q, {0.5 * lb[1], 0.5 * lb[2], 0.5 * lb[3]});
}

Vector3 angularVelocity(const Quaternion& q, const Vector3& L, const Vector3& inertia) {
  return angularVelocity(rotationMatrix(q), L, inertia);
}

}  // namespace granflow::dem
