#include "ListDisplacement.hpp"

#include "granflow/dem/NeighborList.hpp"

namespace granflow::dem {

double largestDisplacement2(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                            const double* __restrict x0, const double* __restrict y0, const double* __restrict z0,
                            std::size_t b, std::size_t e, double Lx, double Ly, double Lz) {
  // A non-periodic direction (L <= 0) gets L = 0, which leaves the displacement as it is.
  const double Px = Lx > 0.0 ? Lx : 0.0, Py = Ly > 0.0 ? Ly : 0.0, Pz = Lz > 0.0 ? Lz : 0.0;
  double largest = 0.0;
#pragma omp simd reduction(max : largest)
  for (std::size_t i = b; i < e; ++i) {
    const double dx = Box::wrapSelect(x[i] - x0[i], Px), dy = Box::wrapSelect(y[i] - y0[i], Py),
                 dz = Box::wrapSelect(z[i] - z0[i], Pz);
    const double d2 = dx * dx + dy * dy + dz * dz;
    largest = d2 > largest ? d2 : largest;
  }
  return largest;
}

}  // namespace granflow::dem
