#include "granflow/dem/Bodies.hpp"

#include "MulAdd.hpp"
#include "granflow/dem/NeighborList.hpp"

#include <algorithm>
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

bool Bodies::areRods() const {
  for (std::size_t b = 0; b < size(); ++b)
    if (!(inertia[b][0] > 0.0 && inertia[b][1] > 0.0 && inertia[b][1] == inertia[b][2])) return false;
  for (const Vector3& o : offset)
    if (o[1] != 0.0 || o[2] != 0.0) return false;
  return true;
}

void Bodies::loadRotationBlock(std::size_t b, int lanes, RotationBlock& B) const {
  for (int j = 0; j < kRotationLanes; ++j) {
    const std::size_t k = b + static_cast<std::size_t>(std::min(j, lanes - 1));
    B.set(j, q[k], L[k], inertia[k]);
  }
}

namespace {

constexpr int W = kRotationLanes;
/// Spheres per body placed in one pass (a longer body takes several).
constexpr int kSpheresPerPass = 8;

/// What the placement of sphere k of each lane reads besides its body's frame: the centre's
/// position and velocity, and the sphere's body-frame offset.
struct PlacementInput {
  alignas(32) double centre[6][W];  // x, y, z, vx, vy, vz
  alignas(32) double offset[3][kSpheresPerPass][W];
};
/// The spheres' x, y, z, vx, vy, vz (their angular velocity is the frame's w).
struct PlacementOutput {
  alignas(32) double v[6][kSpheresPerPass][W];
};

// Spheres [0, n) of every lane, in vector registers across the lanes: each lane computes exactly
// what one body alone would (the periodic wrap as selects), so a sphere's bits depend neither on
// its lane nor on how bodies fall into blocks.
void placeLanes(const BodyFrameBlock& F, const PlacementInput& in, int n, double Lx, double Ly, PlacementOutput& out) {
  for (int k = 0; k < n; ++k) {
#pragma omp simd
    for (int j = 0; j < W; ++j) {
      const double o0 = in.offset[0][k][j], o1 = in.offset[1][k][j], o2 = in.offset[2][k][j];
      const double r0 = F.R[0][j] * o0 + F.R[1][j] * o1 + F.R[2][j] * o2;
      const double r1 = F.R[3][j] * o0 + F.R[4][j] * o1 + F.R[5][j] * o2;
      const double r2 = F.R[6][j] * o0 + F.R[7][j] * o1 + F.R[8][j] * o2;
      const double w0 = F.w[0][j], w1 = F.w[1][j], w2 = F.w[2][j];
      out.v[0][k][j] = Box::intoBox(in.centre[0][j] + r0, Lx);
      out.v[1][k][j] = Box::intoBox(in.centre[1][j] + r1, Ly);
      out.v[2][k][j] = in.centre[2][j] + r2;
      out.v[3][k][j] = in.centre[3][j] + w1 * r2 - w2 * r1;
      out.v[4][k][j] = in.centre[4][j] + w2 * r0 - w0 * r2;
      out.v[5][k][j] = in.centre[5][j] + w0 * r1 - w1 * r0;
    }
  }
}

}  // namespace

namespace {

// A block of rods of C spheres each, stored one after another from body b's first sphere: the
// scalar loop's operations for every sphere with C known at compile time (GCC keeps the stride-C
// stores scalar, but the unrolled loop measured +1.7 % on the AR 1.5 paper box, 2026-12-25).
template <int C>
void placeUniformRodBlock(const Bodies& B, std::size_t b, int lanes, const RodFrameBlock& F, Particles& p, double Lx, double Ly) {
  const std::size_t i0 = B.first[b];
  double* __restrict px = p.x.data() + i0;
  double* __restrict py = p.y.data() + i0;
  double* __restrict pz = p.z.data() + i0;
  double* __restrict pvx = p.vx.data() + i0;
  double* __restrict pvy = p.vy.data() + i0;
  double* __restrict pvz = p.vz.data() + i0;
  double* __restrict pwx = p.wx.data() + i0;
  double* __restrict pwy = p.wy.data() + i0;
  double* __restrict pwz = p.wz.data() + i0;
  const double* __restrict off = B.offset.data()->data() + 3 * (i0 - B.firstParticle);
  const double* __restrict x = B.x.data() + b;
  const double* __restrict y = B.y.data() + b;
  const double* __restrict z = B.z.data() + b;
  const double* __restrict vx = B.vx.data() + b;
  const double* __restrict vy = B.vy.data() + b;
  const double* __restrict vz = B.vz.data() + b;
#pragma omp simd
  for (int j = 0; j < lanes; ++j) {
    const double e0 = F.e[0][j], e1 = F.e[1][j], e2 = F.e[2][j], u0 = F.we[0][j], u1 = F.we[1][j], u2 = F.we[2][j];
    for (int k = 0; k < C; ++k) {
      const int i = C * j + k;
      const double s = off[3 * i];
      px[i] = Box::intoBox(x[j] + s * e0, Lx); py[i] = Box::intoBox(y[j] + s * e1, Ly); pz[i] = z[j] + s * e2;
      pvx[i] = vx[j] + s * u0; pvy[i] = vy[j] + s * u1; pvz[i] = vz[j] + s * u2;
      pwx[i] = F.w[0][j]; pwy[i] = F.w[1][j]; pwz[i] = F.w[2][j];
    }
  }
}

}  // namespace

// A rod's sphere is 6 multiply-adds from its body's frame: scalar code straight into the sphere
// arrays beats staging the lanes through blocks (the general placement's way), whose copies
// cost more than this arithmetic (perf, AR 1.5 paper box, 2026-12-25).
void Bodies::placeRodBlock(std::size_t b, int lanes, const RodFrameBlock& F, Particles& p, double Lx, double Ly) const {
  // Rods of one shape, stored in order (the chute's, kept by the renumbering).
  switch (uniformCount(b, b + static_cast<std::size_t>(lanes))) {
    case 2: return placeUniformRodBlock<2>(*this, b, lanes, F, p, Lx, Ly);
    case 3: return placeUniformRodBlock<3>(*this, b, lanes, F, p, Lx, Ly);
    case 4: return placeUniformRodBlock<4>(*this, b, lanes, F, p, Lx, Ly);
    case 5: return placeUniformRodBlock<5>(*this, b, lanes, F, p, Lx, Ly);
    default: break;
  }
  for (int j = 0; j < lanes; ++j) {
    const std::size_t c = b + static_cast<std::size_t>(j);
    const double cx = x[c], cy = y[c], cz = z[c], cvx = vx[c], cvy = vy[c], cvz = vz[c];
    const double e0 = F.e[0][j], e1 = F.e[1][j], e2 = F.e[2][j], u0 = F.we[0][j], u1 = F.we[1][j], u2 = F.we[2][j];
    const double w0 = F.w[0][j], w1 = F.w[1][j], w2 = F.w[2][j];
    const std::size_t i1 = first[c] + count[c];
    for (std::size_t i = first[c]; i < i1; ++i) {
      const double s = offset[i - firstParticle][0];
      p.x[i] = Box::intoBox(cx + s * e0, Lx); p.y[i] = Box::intoBox(cy + s * e1, Ly); p.z[i] = cz + s * e2;
      p.vx[i] = cvx + s * u0; p.vy[i] = cvy + s * u1; p.vz[i] = cvz + s * u2;
      p.wx[i] = w0; p.wy[i] = w1; p.wz[i] = w2;
    }
  }
}

void Bodies::placeFromBlock(std::size_t b, int lanes, const RotationBlock& B, bool rods, Particles& p, double Lx, double Ly) const {
  if (rods) {
    RodFrameBlock frames;
    rodFrames(B, frames);
    placeRodBlock(b, lanes, frames, p, Lx, Ly);
  } else {
    BodyFrameBlock frames;
    bodyFrames(B, frames);
    placeBlock(b, lanes, frames, p, Lx, Ly);
  }
}

void Bodies::placeBlock(std::size_t b, int lanes, const BodyFrameBlock& F, Particles& p, double Lx, double Ly) const {
  PlacementInput in;
  PlacementOutput out;
  // Lane j holds body b + j; the spare lanes repeat the last body (their results are dropped).
  const auto body = [&](int j) { return b + static_cast<std::size_t>(std::min(j, lanes - 1)); };
  for (int j = 0; j < W; ++j) {
    const std::size_t c = body(j);
    in.centre[0][j] = x[c]; in.centre[1][j] = y[c]; in.centre[2][j] = z[c];
    in.centre[3][j] = vx[c]; in.centre[4][j] = vy[c]; in.centre[5][j] = vz[c];
  }
  std::uint32_t most = 0;
  for (int j = 0; j < lanes; ++j) most = std::max(most, count[b + static_cast<std::size_t>(j)]);
  // Passes of kSpheresPerPass spheres per body; a body with fewer spheres repeats its last one.
  for (std::uint32_t k0 = 0; k0 < most; k0 += kSpheresPerPass) {
    const int n = static_cast<int>(std::min<std::uint32_t>(kSpheresPerPass, most - k0));
    for (int j = 0; j < W; ++j) {
      const std::size_t c = body(j);
      for (int k = 0; k < n; ++k) {
        const std::uint32_t kk = std::min(k0 + static_cast<std::uint32_t>(k), count[c] - 1);
        const Vector3& o = offset[first[c] + kk - firstParticle];
        in.offset[0][k][j] = o[0]; in.offset[1][k][j] = o[1]; in.offset[2][k][j] = o[2];
      }
    }
    placeLanes(F, in, n, Lx, Ly, out);
    for (int j = 0; j < lanes; ++j) {
      const std::size_t c = b + static_cast<std::size_t>(j);
      const std::uint32_t m = std::min<std::uint32_t>(count[c] - std::min(count[c], k0), static_cast<std::uint32_t>(n));
      for (std::uint32_t k = 0; k < m; ++k) {
        const std::size_t i = first[c] + k0 + k;
        p.x[i] = out.v[0][k][j]; p.y[i] = out.v[1][k][j]; p.z[i] = out.v[2][k][j];
        p.vx[i] = out.v[3][k][j]; p.vy[i] = out.v[4][k][j]; p.vz[i] = out.v[5][k][j];
        p.wx[i] = F.w[0][j]; p.wy[i] = F.w[1][j]; p.wz[i] = F.w[2][j];
      }
    }
  }
}

// The lever arms by minimum image (Box::wrapSelect has Box::wrap's value; as selects or as
// branches measured the same on the AR 1.5 yardstick, 2026-12-25).
void Bodies::gatherForces(std::size_t b0, std::size_t b1, const Particles& p, double Lx, double Ly) {
  for (std::size_t b = b0; b < b1; ++b) {
    double F0 = 0.0, F1 = 0.0, F2 = 0.0, T0 = 0.0, T1 = 0.0, T2 = 0.0;
    for (std::uint32_t k = 0; k < count[b]; ++k) {
      const std::size_t i = first[b] + k;
      const double rx = Box::wrapSelect(p.x[i] - x[b], Lx), ry = Box::wrapSelect(p.y[i] - y[b], Ly), rz = p.z[i] - z[b];
      const double fxi = p.fx[i], fyi = p.fy[i], fzi = p.fz[i];
      F0 += fxi; F1 += fyi; F2 += fzi;
      T0 += ry * fzi - rz * fyi + p.tx[i];
      T1 += rz * fxi - rx * fzi + p.ty[i];
      T2 += rx * fyi - ry * fxi + p.tz[i];
    }
    fx[b] = F0; fy[b] = F1; fz[b] = F2;
    torque[b] = {T0, T1, T2};
  }
}

namespace {

// One rod's force and torque about its centre from its spheres (axial offset s, force, torque),
// every product written as mulAdd so that a vector lane and the scalar loop give the same bits.
struct SphereLoad {
  double s, fx, fy, fz, tx, ty, tz;
};
struct RodAxisSums {
  double F0, F1, F2, T0, T1, T2;
};
template <int C, class Load>  // C < 0: count spheres (the general loop)
[[gnu::always_inline]] inline RodAxisSums rodAxisSums(double qw, double qx, double qy, double qz, Load&& load, int count = C) {
  // bodyAxis(q)
  const double ex = mulAdd(-2.0, mulAdd(qy, qy, qz * qz), 1.0), ey = 2.0 * mulAdd(qx, qy, qw * qz),
               ez = 2.0 * mulAdd(qx, qz, -(qw * qy));
  double F0 = 0.0, F1 = 0.0, F2 = 0.0, S0 = 0.0, S1 = 0.0, S2 = 0.0, T0 = 0.0, T1 = 0.0, T2 = 0.0;
  for (int k = 0; k < (C > 0 ? C : count); ++k) {
    const SphereLoad a = load(k);
    F0 += a.fx; F1 += a.fy; F2 += a.fz;
    S0 = mulAdd(a.s, a.fx, S0); S1 = mulAdd(a.s, a.fy, S1); S2 = mulAdd(a.s, a.fz, S2);
    T0 += a.tx; T1 += a.ty; T2 += a.tz;
  }
  // torque = e x (sum of s f) + sum of t
  return {F0, F1, F2, mulAdd(ey, S2, mulAdd(-ez, S1, T0)), mulAdd(ez, S0, mulAdd(-ex, S2, T1)), mulAdd(ex, S1, mulAdd(-ey, S0, T2))};
}

// Rods of C spheres each, stored one after another from body b0's first sphere
// (Bodies::uniformCount()): the same sums as the general loop below, in the same order,
// vectorised across bodies (the per-body loop of unknown length kept GCC scalar; it was 9.6 % of
// an AR 1.5 rod step, perf 2026-12-25).
template <int C>
void gatherUniformRods(Bodies& B, std::size_t b0, std::size_t b1, const Particles& p) {
  const std::size_t i0 = B.first[b0];
  const double* __restrict pfx = p.fx.data() + i0;
  const double* __restrict pfy = p.fy.data() + i0;
  const double* __restrict pfz = p.fz.data() + i0;
  const double* __restrict ptx = p.tx.data() + i0;
  const double* __restrict pty = p.ty.data() + i0;
  const double* __restrict ptz = p.tz.data() + i0;
  const double* __restrict off = B.offset.data()->data() + 3 * (i0 - B.firstParticle);  // (s, 0, 0) per sphere
  const double* __restrict q = B.q.data()->data();
  double* __restrict fx = B.fx.data();
  double* __restrict fy = B.fy.data();
  double* __restrict fz = B.fz.data();
  double* __restrict torque = B.torque.data()->data();
#pragma omp simd
  for (std::size_t b = b0; b < b1; ++b) {
    const double qw = q[4 * b], qx = q[4 * b + 1], qy = q[4 * b + 2], qz = q[4 * b + 3];
    const RodAxisSums r = rodAxisSums<C>(qw, qx, qy, qz, [&](int k) {
      const std::size_t i = C * (b - b0) + static_cast<std::size_t>(k);
      return SphereLoad{off[3 * i], pfx[i], pfy[i], pfz[i], ptx[i], pty[i], ptz[i]};
    });
    fx[b] = r.F0; fy[b] = r.F1; fz[b] = r.F2;
    torque[3 * b] = r.T0; torque[3 * b + 1] = r.T1; torque[3 * b + 2] = r.T2;
  }
}

}  // namespace

std::uint32_t Bodies::uniformCount(std::size_t b0, std::size_t b1) const {
  if (b0 >= b1) return 0;
  const std::uint32_t c = count[b0];
  for (std::size_t b = b0; b < b1; ++b)
    if (count[b] != c || first[b] != first[b0] + (b - b0) * c) return 0;
  return c;
}

void Bodies::gatherRodForces(std::size_t b0, std::size_t b1, const Particles& p, std::uint32_t uniform) {
  switch (uniform) {
    case 2: return gatherUniformRods<2>(*this, b0, b1, p);
    case 3: return gatherUniformRods<3>(*this, b0, b1, p);
    case 4: return gatherUniformRods<4>(*this, b0, b1, p);
    case 5: return gatherUniformRods<5>(*this, b0, b1, p);
    default: break;
  }
  for (std::size_t b = b0; b < b1; ++b) {
    const Quaternion& qb = q[b];
    const RodAxisSums r = rodAxisSums<-1>(qb[0], qb[1], qb[2], qb[3], [&](int k) {
      const std::size_t i = first[b] + static_cast<std::size_t>(k);
      return SphereLoad{offset[i - firstParticle][0], p.fx[i], p.fy[i], p.fz[i], p.tx[i], p.ty[i], p.tz[i]};
    }, static_cast<int>(count[b]));
    fx[b] = r.F0; fy[b] = r.F1; fz[b] = r.F2;
    torque[b] = {r.T0, r.T1, r.T2};
  }
}

// One rotation matrix per body serves the angular velocity and every sphere's offset; both are
// formed for a block of bodies at a time in vector registers (a per-body scalar version took 15 %
// of an AR 1.5 rod step: perf, 2026-12-25).
void Bodies::placeSpheres(std::size_t b0, std::size_t b1, Particles& p, double Lx, double Ly) const {
  const bool rods = areRods();
  RotationBlock block;
  for (std::size_t b = b0; b < b1; b += kRotationLanes) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kRotationLanes, b1 - b));
    loadRotationBlock(b, lanes, block);
    placeFromBlock(b, lanes, block, rods, p, Lx, Ly);
  }
}

}  // namespace granflow::dem
