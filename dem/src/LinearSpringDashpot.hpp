#pragma once
// The contact law of the paper's model (ContactLaw.hpp) as the inline pieces every contact path
// of the engine shares: the pair lanes (ContactBatch.cpp), the base wall and the elastic energy
// (DemEngine.cpp). Written without data-dependent branches (selects only), so that the same
// function compiles to vector code in the lanes and to scalar code at the wall, with the same
// result bits a one-contact branchy version would give.
#include "granflow/dem/ContactLaw.hpp"

#include <array>
#include <cmath>

namespace granflow::dem {

/// The tangential spring's constants, as the kernels read them.
struct TangentialConstants {
  double kt, ct, mu, dt;
  double minusInvKt;  ///< -1 / k_t: the spring back from a capped force
  TangentialConstants(const ContactLaw& law, double step)
      : kt(law.kt), ct(law.ct), mu(law.mu), dt(step), minusInvKt(-1.0 / law.kt) {}
};

/// Cundall-Strack tangential spring (docs/physics.md §2): the stored spring (x0, x1, x2) is rotated
/// into the tangent plane of the separation d keeping its length, v_t dt is added, and the force
/// F_t = -k_t xi - c_t v_t is capped by Coulomb, mu |fn|, the spring following the cap. Returns F_t
/// (on the body d points to) in (f0, f1, f2) and the new spring in (x0, x1, x2). The projection
/// uses d and 1/|d|^2 (invDist2), not the unit normal, so this chain does not wait for the normal
/// part's square root; at a plane wall d is the unit normal and invDist2 = 1.
[[gnu::always_inline]] inline void cundallStrack(double& x0, double& x1, double& x2, double dx, double dy, double dz,
                                                 double invDist2, double vtx, double vty, double vtz, double fn,
                                                 const TangentialConstants& c, double& f0, double& f1, double& f2) {
  const double len2 = x0 * x0 + x1 * x1 + x2 * x2;
  const double along = (x0 * dx + x1 * dy + x2 * dz) * invDist2;
  const double p0 = x0 - along * dx, p1 = x1 - along * dy, p2 = x2 - along * dz;
  const double rotated2 = p0 * p0 + p1 * p1 + p2 * p2;
  // Length kept: xi *= sqrt(len2 / rotated2). The spring turns little in one step, so the ratio
  // is 1 + eps with eps tiny; below 1e-4 the cubic series is exact to round-off (error < 4e-18).
  const double eps = len2 / rotated2 - 1.0;
  const double series = 1.0 + eps * (0.5 - eps * (0.125 - 0.0625 * eps));
  const double keep = rotated2 > 0.0 ? (eps < 1e-4 ? series : std::sqrt(1.0 + eps)) : 1.0;
  // A new contact's spring (len2 = 0) is left as it is.
  x0 = len2 > 0.0 ? keep * p0 : x0;
  x1 = len2 > 0.0 ? keep * p1 : x1;
  x2 = len2 > 0.0 ? keep * p2 : x2;
  x0 = x0 + c.dt * vtx;
  x1 = x1 + c.dt * vty;
  x2 = x2 + c.dt * vtz;
  f0 = (-c.kt) * x0 - c.ct * vtx;
  f1 = (-c.kt) * x1 - c.ct * vty;
  f2 = (-c.kt) * x2 - c.ct * vtz;
  const double ft2 = f0 * f0 + f1 * f1 + f2 * f2;
  const double limit = c.mu * std::fabs(fn);
  const bool slides = ft2 > limit * limit;
  const double cap = limit / std::sqrt(ft2);  // used only when sliding (ft2 > 0 then)
  f0 = slides ? cap * f0 : f0;
  f1 = slides ? cap * f1 : f1;
  f2 = slides ? cap * f2 : f2;
  x0 = slides ? c.minusInvKt * (f0 + c.ct * vtx) : x0;
  x1 = slides ? c.minusInvKt * (f1 + c.ct * vty) : x1;
  x2 = slides ? c.minusInvKt * (f2 + c.ct * vtz) : x2;
}

/// Elastic energy of one contact of overlap delta > 0 and spring xi (m g d).
inline double contactEnergy(const ContactLaw& law, double delta, const std::array<double, 3>& xi) {
  return 0.5 * law.kn * delta * delta + 0.5 * law.kt * (xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
}

}  // namespace granflow::dem
