#include "ListDisplacement.hpp"

#include "granflow/dem/NeighborList.hpp"

#include <cmath>

namespace granflow::dem {

bool listMayMissPairs(const ListDisplacementTest& t, std::size_t b, std::size_t e) {
  const double* __restrict x = t.x;
  const double* __restrict y = t.y;
  const double* __restrict z = t.z;
  const double* __restrict x0 = t.x0;
  const double* __restrict y0 = t.y0;
  const double* __restrict z0 = t.z0;
  const double* __restrict invMass = t.invMass;
  // A non-periodic direction (L <= 0) gets L = 0, which leaves the displacement as it is.
  const double Px = t.Lx > 0.0 ? t.Lx : 0.0, Py = t.Ly > 0.0 ? t.Ly : 0.0, Pz = t.Lz > 0.0 ? t.Lz : 0.0;
  // Two moving spheres i, j whose frames moved U_i, U_j: |U_i - U_j| <= |bx| |z0_i - z0_j|, and
  // |z0_i - z0_j| <= |r_i - r_j| + |D| with D the change of their separation, < 2 r_max + |D| for
  // a pair in contact now; so |D| <= (2 d_max + 2 |bx| r_max) / (1 - |bx|), d_max the largest
  // displacement from a frame, and the pair was missed only if |D| > skin: each moving sphere
  // is held to d <= (skin (1 - |bx|) - 2 |bx| r_max) / 2 (skin/2 for a frame without shear).
  const double shear = std::fabs(t.bx);
  const double limit = 0.5 * (t.skin * (1.0 - shear) - 2.0 * shear * t.rMaxMoving);
  if (!(limit > 0.0)) return true;
  const double limit2 = limit * limit, skin2 = t.skin * t.skin;
  const double ax = t.ax, bx = t.bx, Uy = t.Uy, Uz = t.Uz, lo = t.bandLo, hi = t.bandHi;
  // The largest excess over the sphere's limit (> 0: the list may miss a pair); one vector pass,
  // not a branch per sphere, since the list is kept far more often than rebuilt. (A NaN position
  // passes here; the kick's finiteness check stops it.)
  double largest = -1.0;
#pragma omp simd reduction(max : largest)
  for (std::size_t i = b; i < e; ++i) {
    const double dx = Box::wrapSelect(x[i] - x0[i], Px), dy = Box::wrapSelect(y[i] - y0[i], Py),
                 dz = Box::wrapSelect(z[i] - z0[i], Pz);
    const double sx = dx - (ax + bx * z0[i]), sy = dy - Uy, sz = dz - Uz;
    const double shifted = (sx * sx + sy * sy + sz * sz) - limit2;
    const double plain = (dx * dx + dy * dy + dz * dz) - skin2;
    const bool nearFixed = z[i] >= lo && z[i] <= hi;
    double excess = nearFixed && plain > shifted ? plain : shifted;
    excess = invMass[i] > 0.0 ? excess : -1.0;
    largest = excess > largest ? excess : largest;
  }
  return largest > 0.0;
}

}  // namespace granflow::dem
