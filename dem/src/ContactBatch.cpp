#include "ContactBatch.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace granflow::dem {

ContactConstants::ContactConstants(const ContactLaw& law, double step)
    : kn(law.kn), tangential(law, step),
      bySqrtMEff(law.damping == DampingForm::Restitution ? 2.0 * law.zeta() * std::sqrt(law.kn) : 0.0),
      byMEff(law.damping == DampingForm::Restitution ? 0.0 : law.gammaN) {}

// Every lane runs the same operations; the branches of the one-pair law are selects here, so
// the compiler if-converts the loop into vector code (this file is compiled without errno and
// trap semantics, which lets the square roots vectorise; neither changes a result's bits).
void evaluateContactLanes(ContactLanes& b, int blocks, const ContactConstants& c) {
  constexpr int W = kContactLanes;
  const double kn = c.kn;
  const TangentialConstants tc = c.tangential;
  const double bySqrtMEff = c.bySqrtMEff, byMEff = c.byMEff;
  for (int q = 0; q < blocks * W; q += W) {
#pragma omp simd
    for (int l = q; l < q + W; ++l) {
      const double dx = b.dx[l], dy = b.dy[l], dz = b.dz[l], dist2 = b.dist2[l];
      const double ri = b.ri[l], rj = b.rj[l];
      // 1/|d|^2 and |d| side by side (both from dist2) rather than 1/|d| after the square root.
      const double invDist2 = 1.0 / dist2;
      const double dist = std::sqrt(dist2);
      const double delta = ri + rj - dist;
      b.ratio[l] = delta / (2.0 * std::min(ri, rj));
      const double s = dist * invDist2;
      const double nx = s * dx, ny = s * dy, nz = s * dz;  // from i to j
      // Contact-point velocity of j relative to i: v_j - v_i - (r_j w_j + r_i w_i) x n.
      const double wsx = rj * b.wjx[l] + ri * b.wix[l], wsy = rj * b.wjy[l] + ri * b.wiy[l], wsz = rj * b.wjz[l] + ri * b.wiz[l];
      const double vcx = (b.vjx[l] - b.vix[l]) - (wsy * nz - wsz * ny);
      const double vcy = (b.vjy[l] - b.viy[l]) - (wsz * nx - wsx * nz);
      const double vcz = (b.vjz[l] - b.viz[l]) - (wsx * ny - wsy * nx);
      const double vn = vcx * nx + vcy * ny + vcz * nz;
      // One product is zero, so c_n has the bits of the other.
      const double cn = bySqrtMEff * b.sqrtMEff[l] + byMEff * b.mEff[l];
      const double fn = kn * delta - cn * vn;  // not clamped (as LAMMPS)
      const double vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;
      double x0 = b.xi0[l], x1 = b.xi1[l], x2 = b.xi2[l], f0, f1, f2;
      cundallStrack(x0, x1, x2, dx, dy, dz, invDist2, vtx, vty, vtz, fn, tc, f0, f1, f2);
      b.xi0[l] = x0;
      b.xi1[l] = x1;
      b.xi2[l] = x2;
      // The force on j, and n x F_t (torques r_i n x (-F_t) on i and (-r_j n) x F_t on j).
      b.f[0][l] = fn * nx + f0;
      b.f[1][l] = fn * ny + f1;
      b.f[2][l] = fn * nz + f2;
      b.f[3][l] = ny * f2 - nz * f1;
      b.f[4][l] = nz * f0 - nx * f2;
      b.f[5][l] = nx * f1 - ny * f0;
    }
  }
}

ContactBatch::ContactBatch(const Particles& p, const Box& box, const ContactLaw& law, double dt)
    : P_(p), Lx_(box.Lx), Ly_(box.Ly), Lz_(box.Lz), invLx_(box.Lx > 0.0 ? 1.0 / box.Lx : 0.0),
      invLy_(box.Ly > 0.0 ? 1.0 / box.Ly : 0.0), invLz_(box.Lz > 0.0 ? 1.0 / box.Lz : 0.0), c_(law, dt) {}

// The separations of the span's pairs and the batch's bits, before any pair is compacted: a
// pass whose stores do not depend on a pair's result, so that the loads of successive pairs (the
// pair, then both spheres) overlap. (Measured: this scalar pass beats one with four pairs per AVX2
// register, 1.94 against 1.70e7 sphere-steps/s at the h_stop state, whether the spheres were
// gathered or inserted: the loads, not the arithmetic, bound it.)
// Compiled for the two common cases apart: a box not periodic in z (the chute's) skips that
// axis's image selects, and a batch whose pairs cannot cross (jLimit past every sphere: one part,
// or the slots) skips the crossing test; either way the values are those of the general case.
template <bool WrapZ, bool MayCross, bool Listed>
ContactBatch::ScreenBits ContactBatch::screen(const Pair* pairs, PairSpan span, int n, std::uint32_t jLimit) {
  const double* __restrict x = P_.x.data();
  const double* __restrict y = P_.y.data();
  const double* __restrict z = P_.z.data();
  const double* __restrict radius = P_.radius.data();
  std::uint64_t touches = 0, was = 0, crossing = 0;
  const double Lx = Lx_, Ly = Ly_, Lz = Lz_, iLx = invLx_, iLy = invLy_, iLz = invLz_;
  for (int m = 0; m < n; ++m) {
    const Pair& pr = pairs[Listed ? span.idx[m] : span.first + static_cast<std::uint32_t>(m)];
    const std::uint32_t i = pr.i, j = pr.j;
    // (minimum image by rounding: +1.5-3 % on the yardsticks against wrapSelect, 2026-12-25)
    const double dx = Box::wrapRound(x[j] - x[i], Lx, iLx), dy = Box::wrapRound(y[j] - y[i], Ly, iLy);
    const double dz = WrapZ ? Box::wrapRound(z[j] - z[i], Lz, iLz) : z[j] - z[i];
    const double dist2 = dx * dx + dy * dy + dz * dz;
    const double rsum = radius[i] + radius[j];
    sdx_[m] = dx; sdy_[m] = dy; sdz_[m] = dz; sd2_[m] = dist2;
    touches |= static_cast<std::uint64_t>(dist2 < rsum * rsum) << m;
    was |= static_cast<std::uint64_t>(pr.touching) << m;
    if constexpr (MayCross) crossing |= static_cast<std::uint64_t>(j >= jLimit) << m;
  }
  return {touches & ~crossing, was, crossing};
}

ContactBatch::ScreenBits ContactBatch::screenBatch(const Pair* pairs, PairSpan span, int n, std::uint32_t jLimit) {
  const bool wrapZ = Lz_ > 0.0, mayCross = jLimit < P_.size();
  const auto with = [&]<bool Listed>() {
    if (wrapZ) return mayCross ? screen<true, true, Listed>(pairs, span, n, jLimit) : screen<true, false, Listed>(pairs, span, n, jLimit);
    return mayCross ? screen<false, true, Listed>(pairs, span, n, jLimit) : screen<false, false, Listed>(pairs, span, n, jLimit);
  };
  return span.idx != nullptr ? with.template operator()<true>() : with.template operator()<false>();
}

int ContactBatch::run(Pair* pairs, PairSpan span, int n, std::uint32_t jLimit, double* slots, bool toSlots,
                      PairHit* hits, double& overlap, long& started) {
  constexpr int W = kContactLanes;
  ContactLanes& b = lanes_;
  // The particle arrays as local pointers: the stores into the pairs below could alias them
  // otherwise, and every pair would reload them.
  const double* __restrict radius = P_.radius.data();
  // 1. The screen; then, by its bits, the pairs whose contact began or ended (a few per batch)
  // and the pairs in contact, each taking the next elements of the lanes' arrays.
  const ScreenBits bits = screenBatch(pairs, span, n, jLimit);
  const auto pairAt = [&](int m) { return span.idx != nullptr ? span.idx[m] : span.first + static_cast<std::uint32_t>(m); };
  const std::uint64_t changed = (bits.touches ^ bits.was) & ~bits.crossing;
  started += std::popcount(bits.touches & ~bits.was);
  for (std::uint64_t r = changed; r != 0; r &= r - 1) {
    Pair& pr = pairs[pairAt(std::countr_zero(r))];
    pr.touching = !pr.touching;
    // A contact that ended releases its spring (a pair out of contact holds a zero spring).
    if (!pr.touching) pr.xi = {0.0, 0.0, 0.0};
  }
  int ne = 0;
  for (std::uint64_t r = bits.touches; r != 0; r &= r - 1) {
    const int m = std::countr_zero(r);
    b.dx[ne] = sdx_[m]; b.dy[ne] = sdy_[m]; b.dz[ne] = sdz_[m]; b.dist2[ne] = sd2_[m];
    evaluated_[ne] = pairAt(m);
    ++ne;
  }
  const auto out = [&](int e) {
    return toSlots ? PairHit{evaluated_[e], 1, slots + kForceValues * static_cast<std::size_t>(evaluated_[e])}
                   : PairHit{evaluated_[e], ContactLanes::N, &lanes_.f[0][e]};
  };
  int nh = 0;
  if (bits.crossing == 0) {
    for (; nh < ne; ++nh) hits[nh] = out(nh);
  } else {  // the crossing pairs in contact (evaluated before, into their slots) in pair order too
    int e = 0;
    for (std::uint64_t r = bits.touches | (bits.crossing & bits.was); r != 0; r &= r - 1) {
      const int m = std::countr_zero(r);
      const std::uint32_t k = pairAt(m);
      if ((bits.crossing >> m) & 1u) hits[nh++] = {k, 1, slots + kForceValues * static_cast<std::size_t>(k)};
      else hits[nh++] = out(e++);
    }
  }
  if (ne == 0) return nh;
  // 2. The rest of each contact's data, then the lanes; a short last block repeats its last pair
  // in the spare lanes (their results are dropped).
  const int blocks = (ne + W - 1) / W;
  for (int e = ne; e < blocks * W; ++e) {
    b.dx[e] = b.dx[ne - 1]; b.dy[e] = b.dy[ne - 1]; b.dz[e] = b.dz[ne - 1]; b.dist2[e] = b.dist2[ne - 1];
    evaluated_[e] = evaluated_[ne - 1];
  }
  const double* __restrict vx = P_.vx.data();
  const double* __restrict vy = P_.vy.data();
  const double* __restrict vz = P_.vz.data();
  const double* __restrict wx = P_.wx.data();
  const double* __restrict wy = P_.wy.data();
  const double* __restrict wz = P_.wz.data();
  for (int e = 0; e < blocks * W; ++e) {
    const Pair& pr = pairs[evaluated_[e]];
    const std::size_t i = pr.i, j = pr.j;
    b.ri[e] = radius[i]; b.rj[e] = radius[j];
    b.vix[e] = vx[i]; b.viy[e] = vy[i]; b.viz[e] = vz[i];
    b.vjx[e] = vx[j]; b.vjy[e] = vy[j]; b.vjz[e] = vz[j];
    b.wix[e] = wx[i]; b.wiy[e] = wy[i]; b.wiz[e] = wz[i];
    b.wjx[e] = wx[j]; b.wjy[e] = wy[j]; b.wjz[e] = wz[j];
    b.mEff[e] = pr.mEff; b.sqrtMEff[e] = pr.sqrtMEff;
    b.xi0[e] = pr.xi[0]; b.xi1[e] = pr.xi[1]; b.xi2[e] = pr.xi[2];
  }
  evaluateContactLanes(b, blocks, c_);
  double worst = overlap;
  for (int e = 0; e < ne; ++e) {
    pairs[evaluated_[e]].xi = {b.xi0[e], b.xi1[e], b.xi2[e]};
    if (toSlots) {  // (else the hits read the force where the lanes left it)
      double* to = slots + kForceValues * static_cast<std::size_t>(evaluated_[e]);
      for (int v = 0; v < kForceValues; ++v) to[v] = b.f[v][e];
    }
    worst = std::max(worst, b.ratio[e]);
  }
  overlap = worst;
  return nh;
}

}  // namespace granflow::dem
