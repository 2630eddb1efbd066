#include "ListDisplacement.hpp"

#include "granflow/dem/NeighborList.hpp"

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
  const double half2 = 0.25 * t.skin * t.skin, skin2 = t.skin * t.skin;
  const double Ux = t.Ux, Uy = t.Uy, Uz = t.Uz, lo = t.bandLo, hi = t.bandHi;
  // The largest excess over the sphere's limit (> 0: the list may miss a pair); one vector pass,
  // not a branch per sphere, since the list is kept far more often than rebuilt. (A NaN position
  // passes here; the kick's finiteness check stops it.)
  double largest = -1.0;
#pragma omp simd reduction(max : largest)
  for (std::size_t i = b; i < e; ++i) {
    const double dx = Box::wrapSelect(x[i] - x0[i], Px), dy = Box::wrapSelect(y[i] - y0[i], Py),
                 dz = Box::wrapSelect(z[i] - z0[i], Pz);
    const double sx = dx - Ux, sy = dy - Uy, sz = dz - Uz;
    const double shifted = (sx * sx + sy * sy + sz * sz) - half2;
    const double plain = (dx * dx + dy * dy + dz * dz) - skin2;
    const bool nearFixed = z[i] >= lo && z[i] <= hi;
    double excess = nearFixed && plain > shifted ? plain : shifted;
    excess = invMass[i] > 0.0 ? excess : -1.0;
    largest = excess > largest ? excess : largest;
  }
  return largest > 0.0;
}

}  // namespace granflow::dem
