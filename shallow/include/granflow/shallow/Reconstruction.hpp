#pragma once
// Slope limiters for the MUSCL reconstruction (second order in space). Both keep a
// reconstructed depth within its neighbours' range, so h >= 0 at faces whenever cell h >= 0.
#include <cmath>
#include <type_traits>

namespace granflow::shallow {

enum class Limiter { None, Minmod, VanLeer };

/// The limited slope (per cell) from the backward and forward differences a, b, with the
/// limiter known at compile time. Written as selects, not branches, so that a loop over cells
/// vectorises; the value is computed by the same operations either way.
template <Limiter L>
inline double limitedSlopeOf(double a, double b) {
  if constexpr (L == Limiter::None) {
    return 0.0;
  } else {
    const double s = L == Limiter::Minmod ? (std::fabs(a) < std::fabs(b) ? a : b) : 2.0 * a * b / (a + b);
    return a * b <= 0.0 ? 0.0 : s;
  }
}

/// The limited slope with the limiter chosen at run time.
inline double limitedSlope(Limiter limiter, double a, double b) {
  switch (limiter) {
    case Limiter::None: return limitedSlopeOf<Limiter::None>(a, b);
    case Limiter::Minmod: return limitedSlopeOf<Limiter::Minmod>(a, b);
    case Limiter::VanLeer: return limitedSlopeOf<Limiter::VanLeer>(a, b);
  }
  return 0.0;
}

/// Calls body with the limiter as a compile-time constant (std::integral_constant), so that a
/// loop inside body compiles limitedSlopeOf<L> in.
template <class Body>
inline void withLimiter(Limiter limiter, Body body) {
  switch (limiter) {
    case Limiter::None: body(std::integral_constant<Limiter, Limiter::None>{}); return;
    case Limiter::Minmod: body(std::integral_constant<Limiter, Limiter::Minmod>{}); return;
    case Limiter::VanLeer: body(std::integral_constant<Limiter, Limiter::VanLeer>{}); return;
  }
}

}  // namespace granflow::shallow
