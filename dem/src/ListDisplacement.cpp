#include "ListDisplacement.hpp"

#include "granflow/dem/NeighborList.hpp"

#include <cmath>

namespace granflow::dem {

namespace {

// A test's constants as its loop reads them.
struct Limits {
  double ax, bx, Uy, Uz, lo, hi;
  double limit2, skin2;
  bool possible;  ///< false: the frame's shear alone may close the skin
};

Limits limitsOf(const ListDisplacementTest& t) {
  // Two moving spheres i, j whose frames moved U_i, U_j: |U_i - U_j| <= |bx| |z0_i - z0_j|, and
  // |z0_i - z0_j| <= |r_i - r_j| + |D| with D the change of their separation, < 2 r_max + |D| for
  // a pair in contact now; so |D| <= (2 d_max + 2 |bx| r_max) / (1 - |bx|), d_max the largest
  // displacement from a frame, and the pair was missed only if |D| > skin: each moving sphere
  // is held to d <= (skin (1 - |bx|) - 2 |bx| r_max) / 2 (skin/2 for a frame without shear).
  const double shear = std::fabs(t.bx);
  const double limit = 0.5 * (t.skin * (1.0 - shear) - 2.0 * shear * t.rMaxMoving);
  return {t.ax, t.bx, t.Uy, t.Uz, t.bandLo, t.bandHi, limit * limit, t.skin * t.skin, limit > 0.0};
}

// The periodic lengths and their inverses (0 and 0 for an open direction, which leaves a
// displacement as it is). A displacement is wrapped by rounding (Box::wrapRound, three
// operations instead of wrapSelect's six): the two differ only for a displacement of half the
// box, which fails either test.
struct Period {
  double L[3], invL[3];
  [[gnu::always_inline]] double wrap(double d, int k) const { return Box::wrapRound(d, L[k], invL[k]); }
};

Period periodOf(const ListDisplacementTest& t) {
  Period P{};
  const double L[3] = {t.Lx, t.Ly, t.Lz};
  for (int k = 0; k < 3; ++k) {
    P.L[k] = L[k] > 0.0 ? L[k] : 0.0;
    P.invL[k] = L[k] > 0.0 ? 1.0 / L[k] : 0.0;
  }
  return P;
}

// Sphere i's excess over its limit (> 0: a pair may have been missed), displaced (dx, dy, dz)
// from its reference, whose height is z0, now at height z. (A NaN position passes here; the
// kick's finiteness check stops it.)
inline double excessOf(const Limits& q, double dx, double dy, double dz, double z0, double z) {
  const double sx = dx - (q.ax + q.bx * z0), sy = dy - q.Uy, sz = dz - q.Uz;
  const double shifted = (sx * sx + sy * sy + sz * sz) - q.limit2;
  const double plain = (dx * dx + dy * dy + dz * dz) - q.skin2;
  const bool nearFixed = z >= q.lo && z <= q.hi;
  return nearFixed && plain > shifted ? plain : shifted;
}

// One vector pass with the largest excess as a reduction, not a branch per sphere, since the
// list is kept far more often than rebuilt; with `Two`, the second test's reference too (each
// position and mass read once).
template <bool Two>
DisplacementVerdicts largestExcesses(const ListDisplacementTest& a, const ListDisplacementTest& c, std::size_t b, std::size_t e) {
  const double* __restrict x = a.x;
  const double* __restrict y = a.y;
  const double* __restrict z = a.z;
  const double* __restrict ax0 = a.x0;
  const double* __restrict ay0 = a.y0;
  const double* __restrict az0 = a.z0;
  const double* __restrict cx0 = c.x0;
  const double* __restrict cy0 = c.y0;
  const double* __restrict cz0 = c.z0;
  const double* __restrict invMass = a.invMass;
  const Period P = periodOf(a);
  const Limits qa = limitsOf(a), qc = limitsOf(c);
  double largestA = -1.0, largestC = -1.0;
#pragma omp simd reduction(max : largestA, largestC)
  for (std::size_t i = b; i < e; ++i) {
    const double xi = x[i], yi = y[i], zi = z[i];
    const bool moving = invMass[i] > 0.0;
    double excess = excessOf(qa, P.wrap(xi - ax0[i], 0), P.wrap(yi - ay0[i], 1), P.wrap(zi - az0[i], 2), az0[i], zi);
    excess = moving ? excess : -1.0;
    largestA = excess > largestA ? excess : largestA;
    if constexpr (Two) {
      excess = excessOf(qc, P.wrap(xi - cx0[i], 0), P.wrap(yi - cy0[i], 1), P.wrap(zi - cz0[i], 2), cz0[i], zi);
      excess = moving ? excess : -1.0;
      largestC = excess > largestC ? excess : largestC;
    }
  }
  return {largestA > 0.0 || !qa.possible, Two && (largestC > 0.0 || !qc.possible)};
}

}  // namespace

bool listMayMissPairs(const ListDisplacementTest& t, std::size_t b, std::size_t e) {
  return largestExcesses<false>(t, t, b, e).first;
}

DisplacementVerdicts twoReferencesMayMiss(const ListDisplacementTest& first, const ListDisplacementTest& second, std::size_t b,
                                          std::size_t e) {
  return largestExcesses<true>(first, second, b, e);
}

}  // namespace granflow::dem
