#include "ListDisplacement.hpp"

namespace granflow::dem {

namespace {
// Box::wrap as selects: the same value for every d (for L <= 0 both selects leave d as it is).
[[gnu::always_inline]] inline double wrap(double d, double L, double half) {
  d = d > half ? d - L : d;
  return d < -half ? d + L : d;
}
}  // namespace

double largestDisplacement2(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                            const double* __restrict x0, const double* __restrict y0, const double* __restrict z0,
                            std::size_t b, std::size_t e, double Lx, double Ly, double Lz) {
  // A non-periodic direction (L <= 0) gets L = 0 and an infinite half, so neither select fires.
  const double Px = Lx > 0.0 ? Lx : 0.0, Py = Ly > 0.0 ? Ly : 0.0, Pz = Lz > 0.0 ? Lz : 0.0;
  const double inf = __builtin_inf();
  const double hx = Lx > 0.0 ? 0.5 * Lx : inf, hy = Ly > 0.0 ? 0.5 * Ly : inf, hz = Lz > 0.0 ? 0.5 * Lz : inf;
  double largest = 0.0;
#pragma omp simd reduction(max : largest)
  for (std::size_t i = b; i < e; ++i) {
    const double dx = wrap(x[i] - x0[i], Px, hx), dy = wrap(y[i] - y0[i], Py, hy), dz = wrap(z[i] - z0[i], Pz, hz);
    const double d2 = dx * dx + dy * dy + dz * dz;
    largest = d2 > largest ? d2 : largest;
  }
  return largest;
}

}  // namespace granflow::dem
