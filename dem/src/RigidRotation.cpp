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

// The NO_SQUISH free rotation of a block of bodies, one per lane, as a structure of arrays:
// every step below is a loop over the lanes whose iterations are independent, so the compiler
// runs kRotationLanes bodies per vector instruction, and each lane gets exactly the operations
// the one body would (a body's result does not depend on its lane or on its neighbours).
constexpr int W = kRotationLanes;
using Lanes = double[W];

// sin(x) / x and cos(x) from x^2 by their Taylor series to x^6 and x^8: a step turns a body by
// |w| dt ~ 1e-3 rad or less, where these are exact to round-off (next terms below 1e-22 relative
// for |x| < kSeriesLimit) and several times cheaper than libm, which took a fifth of a rod step.
// Larger angles are redone with libm by the callers.
constexpr double kSeriesLimit = 0.02;
inline double sinOverX(double x2) {
  constexpr double k6 = 1.0 / 6.0, k20 = 1.0 / 20.0, k42 = 1.0 / 42.0;
  return 1.0 - x2 * k6 * (1.0 - x2 * k20 * (1.0 - x2 * k42));
}
inline double cosine(double x2) {
  constexpr double k12 = 1.0 / 12.0, k30 = 1.0 / 30.0, k56 = 1.0 / 56.0;
  return 1.0 - 0.5 * x2 * (1.0 - x2 * k12 * (1.0 - x2 * k30 * (1.0 - x2 * k56)));
}

// A symmetric top's 1 / I_perp and 1 / I_axial - 1 / I_perp with one division (divisions were
// half the cost of its rotation).
inline void inverseMoments(double axial, double perp, double& iP, double& dI) {
  const double r = 1.0 / (axial * perp);
  iP = axial * r;
  dI = (perp - axial) * r;
}

// What the symmetric top's rotation and frames share for lane j: 1 / I_perp, 1 / I_axial -
// 1 / I_perp, the axis e and L . e.
struct TopLane {
  double iP, dI, ex, ey, ez, Le;
};
inline TopLane topLane(const RotationBlock& B, int j) {
  TopLane t;
  inverseMoments(B.inertia[0][j], B.inertia[1][j], t.iP, t.dI);
  const Vector3 e = bodyAxis({B.q[0][j], B.q[1][j], B.q[2][j], B.q[3][j]});
  t.ex = e[0];
  t.ey = e[1];
  t.ez = e[2];
  t.Le = B.L[0][j] * t.ex + B.L[1][j] * t.ey + B.L[2][j] * t.ez;
  return t;
}

// Exact free rotation about body axis k for time dt, all lanes: P_k q = q * e_k gives the
// sub-rotation's angle dt (p . P_k q) / (4 I_k) and (p, q) <- cos (p, q) + sin (P_k p, P_k q).
// c4 = 1 / (4 I_k) per lane (0 for a zero moment), formed once per step: a division here would
// sit on the five sub-rotations' chain of dependent operations.
template <int K>
void rotateAbout(Lanes* p, Lanes* q, const Lanes& c4, double dt) {
  // P_K as (source index, sign) per component: P_1 q = (-q1, q0, q3, -q2), P_2 q = (-q2, -q3,
  // q0, q1), P_3 q = (-q3, q2, -q1, q0).
  constexpr int src[3][4] = {{1, 0, 3, 2}, {2, 3, 0, 1}, {3, 2, 1, 0}};
  constexpr double sgn[3][4] = {{-1, 1, 1, -1}, {-1, -1, 1, 1}, {-1, 1, -1, 1}};
  constexpr int r = K - 1;
  alignas(32) Lanes x, s, c;
#pragma omp simd
  for (int j = 0; j < W; ++j) {
    double dot = 0.0;
    for (int i = 0; i < 4; ++i) dot += p[i][j] * (sgn[r][i] * q[src[r][i]][j]);
    x[j] = dt * (dot * c4[j]);
    const double x2 = x[j] * x[j];
    s[j] = x[j] * sinOverX(x2);
    c[j] = cosine(x2);
  }
  for (int j = 0; j < W; ++j)
    if (!(std::fabs(x[j]) < kSeriesLimit)) {
      s[j] = std::sin(x[j]);
      c[j] = std::cos(x[j]);
    }
#pragma omp simd
  for (int j = 0; j < W; ++j) {
    double pn[4], qn[4];
    for (int i = 0; i < 4; ++i) {
      pn[i] = c[j] * p[i][j] + s[j] * (sgn[r][i] * p[src[r][i]][j]);
      qn[i] = c[j] * q[i][j] + s[j] * (sgn[r][i] * q[src[r][i]][j]);
    }
    for (int i = 0; i < 4; ++i) {
      p[i][j] = pn[i];
      q[i][j] = qn[i];
    }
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

void freeRotation(RotationBlock& B, double dt) {
  alignas(32) Lanes p[4], c4[3];
#pragma omp simd
  for (int j = 0; j < W; ++j) {
    const double w = B.q[0][j], x = B.q[1][j], y = B.q[2][j], z = B.q[3][j];
    const double Lx = B.L[0][j], Ly = B.L[1][j], Lz = B.L[2][j];
    // L_body = q* (0, L) q, then the conjugate momentum p = 2 q (0, L_body).
    const double aw = x * Lx + y * Ly + z * Lz, ax = w * Lx - y * Lz + z * Ly, ay = w * Ly + x * Lz - z * Lx,
                 az = w * Lz - x * Ly + y * Lx;  // q* (0, L)
    const double bx = aw * x + ax * w + ay * z - az * y, by = aw * y - ax * z + ay * w + az * x,
                 bz = aw * z + ax * y - ay * x + az * w;  // (q* (0, L)) q: (0, L_body)
    p[0][j] = 2.0 * (-x * bx - y * by - z * bz);
    p[1][j] = 2.0 * (w * bx + y * bz - z * by);
    p[2][j] = 2.0 * (w * by - x * bz + z * bx);
    p[3][j] = 2.0 * (w * bz + x * by - y * bx);
    for (int k = 0; k < 3; ++k) c4[k][j] = B.inertia[k][j] > 0.0 ? 0.25 / B.inertia[k][j] : 0.0;
  }
  rotateAbout<3>(p, B.q, c4[2], 0.5 * dt);
  rotateAbout<2>(p, B.q, c4[1], 0.5 * dt);
  rotateAbout<1>(p, B.q, c4[0], dt);
  rotateAbout<2>(p, B.q, c4[1], 0.5 * dt);
  rotateAbout<3>(p, B.q, c4[2], 0.5 * dt);
#pragma omp simd
  for (int j = 0; j < W; ++j) {
    // Renormalise against round-off drift only (each rotation keeps |q| exactly).
    const double n = std::sqrt(B.q[0][j] * B.q[0][j] + B.q[1][j] * B.q[1][j] + B.q[2][j] * B.q[2][j] + B.q[3][j] * B.q[3][j]);
    const double w = B.q[0][j] / n, x = B.q[1][j] / n, y = B.q[2][j] / n, z = B.q[3][j] / n;
    B.q[0][j] = w;
    B.q[1][j] = x;
    B.q[2][j] = y;
    B.q[3][j] = z;
    // (0, 2 L_body) = q* p, then L = q (0, L_body) q*.
    const double lx = 0.5 * (w * p[1][j] - x * p[0][j] - y * p[3][j] + z * p[2][j]);
    const double ly = 0.5 * (w * p[2][j] + x * p[3][j] - y * p[0][j] - z * p[1][j]);
    const double lz = 0.5 * (w * p[3][j] - x * p[2][j] + y * p[1][j] - z * p[0][j]);
    const double cw = -x * lx - y * ly - z * lz, cx = w * lx + y * lz - z * ly, cy = w * ly - x * lz + z * lx,
                 cz = w * lz + x * ly - y * lx;  // q (0, L_body)
    B.L[0][j] = -cw * x + cx * w - cy * z + cz * y;
    B.L[1][j] = -cw * y + cx * z + cy * w - cz * x;
    B.L[2][j] = -cw * z - cx * y + cy * x + cz * w;
  }
}

void symmetricFreeRotation(RotationBlock& B, double dt) {
  // a: the precession's half angle (its square) and the factor of L in its quaternion's vector
  // part, sin a / |L| = (dt / (2 I_perp)) sin(a) / a; b: the spin's half angle.
  alignas(32) Lanes a2, va, ca, b, sb, cb, hp;
#pragma omp simd
  for (int j = 0; j < W; ++j) {
    const TopLane t = topLane(B, j);
    const double Lx = B.L[0][j], Ly = B.L[1][j], Lz = B.L[2][j];
    hp[j] = 0.5 * dt * t.iP;
    a2[j] = hp[j] * hp[j] * (Lx * Lx + Ly * Ly + Lz * Lz);
    b[j] = 0.5 * dt * t.Le * t.dI;
    va[j] = hp[j] * sinOverX(a2[j]);
    ca[j] = cosine(a2[j]);
    const double b2 = b[j] * b[j];
    sb[j] = b[j] * sinOverX(b2);
    cb[j] = cosine(b2);
  }
  for (int j = 0; j < W; ++j) {
    if (!(a2[j] < kSeriesLimit * kSeriesLimit)) {
      const double a = std::sqrt(a2[j]);
      va[j] = hp[j] * (std::sin(a) / a);
      ca[j] = std::cos(a);
    }
    if (!(std::fabs(b[j]) < kSeriesLimit)) {
      sb[j] = std::sin(b[j]);
      cb[j] = std::cos(b[j]);
    }
  }
#pragma omp simd
  for (int j = 0; j < W; ++j) {
    const double w = B.q[0][j], x = B.q[1][j], y = B.q[2][j], z = B.q[3][j];
    // r = q (cos b, sin b, 0, 0): the spin about the body axis.
    const double rw = w * cb[j] - x * sb[j], rx = x * cb[j] + w * sb[j], ry = y * cb[j] + z * sb[j], rz = z * cb[j] - y * sb[j];
    // (cos a, va L) r: the precession about L in space.
    const double a0 = ca[j], a1 = va[j] * B.L[0][j], a2l = va[j] * B.L[1][j], a3 = va[j] * B.L[2][j];
    const double nw = a0 * rw - a1 * rx - a2l * ry - a3 * rz, nx = a0 * rx + a1 * rw + a2l * rz - a3 * ry,
                 ny = a0 * ry - a1 * rz + a2l * rw + a3 * rx, nz = a0 * rz + a1 * ry - a2l * rx + a3 * rw;
    // Renormalise against round-off drift only (both factors are unit to round-off): with
    // |q|^2 = 1 + eps, 1 / |q| = 1.5 - 0.5 |q|^2 to O(eps^2), and each step squares what is left.
    const double f = 1.5 - 0.5 * (nw * nw + nx * nx + ny * ny + nz * nz);
    B.q[0][j] = nw * f;
    B.q[1][j] = nx * f;
    B.q[2][j] = ny * f;
    B.q[3][j] = nz * f;
  }
}

void symmetricFreeRotation(Quaternion& q, const Vector3& L, const Vector3& inertia, double dt) {
  RotationBlock B;
  for (int j = 0; j < W; ++j) B.set(j, q, L, inertia);
  symmetricFreeRotation(B, dt);
  Vector3 unchanged;
  B.get(0, q, unchanged);
}

void rodFrames(const RotationBlock& B, RodFrameBlock& F) {
#pragma omp simd
  for (int j = 0; j < W; ++j) {
    const TopLane t = topLane(B, j);
    const double Lx = B.L[0][j], Ly = B.L[1][j], Lz = B.L[2][j];
    const double iP = t.iP, ex = t.ex, ey = t.ey, ez = t.ez, k = t.Le * t.dI;
    F.e[0][j] = ex; F.e[1][j] = ey; F.e[2][j] = ez;
    F.w[0][j] = iP * Lx + k * ex; F.w[1][j] = iP * Ly + k * ey; F.w[2][j] = iP * Lz + k * ez;
    F.we[0][j] = iP * (Ly * ez - Lz * ey); F.we[1][j] = iP * (Lz * ex - Lx * ez); F.we[2][j] = iP * (Lx * ey - Ly * ex);
  }
}

void bodyFrames(const RotationBlock& B, BodyFrameBlock& F) {
#pragma omp simd
  for (int j = 0; j < W; ++j) {
    const double w = B.q[0][j], x = B.q[1][j], y = B.q[2][j], z = B.q[3][j];
    // rotationMatrix(q), lane by lane.
    const double r00 = 1.0 - 2.0 * (y * y + z * z), r01 = 2.0 * (x * y - w * z), r02 = 2.0 * (x * z + w * y);
    const double r10 = 2.0 * (x * y + w * z), r11 = 1.0 - 2.0 * (x * x + z * z), r12 = 2.0 * (y * z - w * x);
    const double r20 = 2.0 * (x * z - w * y), r21 = 2.0 * (y * z + w * x), r22 = 1.0 - 2.0 * (x * x + y * y);
    F.R[0][j] = r00; F.R[1][j] = r01; F.R[2][j] = r02;
    F.R[3][j] = r10; F.R[4][j] = r11; F.R[5][j] = r12;
    F.R[6][j] = r20; F.R[7][j] = r21; F.R[8][j] = r22;
    // L in the body frame (R^T L), over the principal moments, back to space (R).
    const double Lx = B.L[0][j], Ly = B.L[1][j], Lz = B.L[2][j];
    const double b0 = r00 * Lx + r10 * Ly + r20 * Lz, b1 = r01 * Lx + r11 * Ly + r21 * Lz, b2 = r02 * Lx + r12 * Ly + r22 * Lz;
    const double I0 = B.inertia[0][j], I1 = B.inertia[1][j], I2 = B.inertia[2][j];
    const double o0 = I0 > 0.0 ? b0 / I0 : 0.0, o1 = I1 > 0.0 ? b1 / I1 : 0.0, o2 = I2 > 0.0 ? b2 / I2 : 0.0;
    F.w[0][j] = r00 * o0 + r01 * o1 + r02 * o2;
    F.w[1][j] = r10 * o0 + r11 * o1 + r12 * o2;
    F.w[2][j] = r20 * o0 + r21 * o1 + r22 * o2;
  }
}

void freeRotation(Quaternion& q, Vector3& L, const Vector3& inertia, double dt) {
  // One body in every lane of a block: the same operations as the engine's blocks.
  RotationBlock B;
  for (int j = 0; j < W; ++j) B.set(j, q, L, inertia);
  freeRotation(B, dt);
  B.get(0, q, L);
}

Vector3 angularVelocity(const Quaternion& q, const Vector3& L, const Vector3& inertia) {
  return angularVelocity(rotationMatrix(q), L, inertia);
}

}  // namespace granflow::dem
