#include "granflow/dem/Bodies.hpp"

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

// A rod's sphere is 6 multiply-adds from its body's frame: scalar code straight into the sphere
// arrays beats staging the lanes through blocks (the general placement's way), whose copies
// cost more than this arithmetic (perf, AR 1.5 paper box, 2026-12-25).
void Bodies::placeRodBlock(std::size_t b, int lanes, const RodFrameBlock& F, Particles& p, double Lx, double Ly) const {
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

void Bodies::gatherRodForces(std::size_t b0, std::size_t b1, const Particles& p) {
  for (std::size_t b = b0; b < b1; ++b) {
    const Vector3 e = bodyAxis(q[b]);
    const double ex = e[0], ey = e[1], ez = e[2];
    double F0 = 0.0, F1 = 0.0, F2 = 0.0, S0 = 0.0, S1 = 0.0, S2 = 0.0, T0 = 0.0, T1 = 0.0, T2 = 0.0;
    const std::size_t i0 = first[b], i1 = i0 + count[b];
    for (std::size_t i = i0; i < i1; ++i) {
      const double s = offset[i - firstParticle][0];
      const double fxi = p.fx[i], fyi = p.fy[i], fzi = p.fz[i];
      F0 += fxi; F1 += fyi; F2 += fzi;
      S0 += s * fxi; S1 += s * fyi; S2 += s * fzi;
      T0 += p.tx[i]; T1 += p.ty[i]; T2 += p.tz[i];
    }
    fx[b] = F0; fy[b] = F1; fz[b] = F2;
    torque[b] = {ey * S2 - ez * S1 + T0, ez * S0 - ex * S2 + T1, ex * S1 - ey * S0 + T2};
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
