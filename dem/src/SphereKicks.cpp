#include "SphereKicks.hpp"

#include <cmath>

namespace granflow::dem {

namespace {
// Into [0, L) by one shift, as selects; for L = 0 (not periodic) both leave v as it is.
[[gnu::always_inline]] inline double into(double v, double L) {
  v = v >= L ? v - L : v;
  return v < 0.0 ? v + L : v;
}

// The per-sphere arrays of both passes. (The loops are omp simd: the iterations are independent
// by construction, so the pointers need no restrict.)
struct KickArrays {
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
  const double *fx, *fy, *fz, *tx, *ty, *tz, *invMass, *invInertia;
  explicit KickArrays(Particles& p)
      : x(p.x.data()), y(p.y.data()), z(p.z.data()), vx(p.vx.data()), vy(p.vy.data()), vz(p.vz.data()), wx(p.wx.data()),
        wy(p.wy.data()), wz(p.wz.data()), fx(p.fx.data()), fy(p.fy.data()), fz(p.fz.data()), tx(p.tx.data()),
        ty(p.ty.data()), tz(p.tz.data()), invMass(p.invMass.data()), invInertia(p.invInertia.data()) {}
  /// v += h F/m, w += h T/I of sphere i.
  [[gnu::always_inline]] void halfKick(std::size_t i, double h) const {
    const double im = invMass[i], ii = invInertia[i];
    vx[i] += h * fx[i] * im; vy[i] += h * fy[i] * im; vz[i] += h * fz[i] * im;
    wx[i] += h * tx[i] * ii; wy[i] += h * ty[i] * ii; wz[i] += h * tz[i] * ii;
  }
};
}  // namespace

void kickDrift(Particles& p, std::size_t b, std::size_t e, double dt, double Lx, double Ly, double Lz) {
  const double h = 0.5 * dt;
  const KickArrays a(p);
  // A non-periodic direction has L = 0 here, whatever its sign in the box.
  const double Px = Lx > 0.0 ? Lx : 0.0, Py = Ly > 0.0 ? Ly : 0.0, Pz = Lz > 0.0 ? Lz : 0.0;
#pragma omp simd
  for (std::size_t i = b; i < e; ++i) {
    a.halfKick(i, h);
    a.x[i] = into(a.x[i] + dt * a.vx[i], Px);
    a.y[i] = into(a.y[i] + dt * a.vy[i], Py);
    a.z[i] = into(a.z[i] + dt * a.vz[i], Pz);
  }
}

bool kickCheck(Particles& p, std::size_t b, std::size_t e, double dt, double lossBelowZ) {
  const double h = 0.5 * dt;
  const KickArrays a(p);
  int bad = 0;
#pragma omp simd reduction(| : bad)
  for (std::size_t i = b; i < e; ++i) {
    a.halfKick(i, h);
    // !(a < b) is true for NaN as well; a non-finite value makes the sum non-finite.
    const double probe = a.x[i] + a.z[i] + a.vx[i] + a.vz[i];
    bad |= static_cast<int>(a.z[i] < lossBelowZ && a.invMass[i] > 0.0) | static_cast<int>(!(std::fabs(probe) < 1e300));
  }
  return bad != 0;
}

}  // namespace granflow::dem
