#pragma once
// Slope limiters for the MUSCL reconstruction (second order in space). Both keep a
// reconstructed depth within its neighbours' range, so h >= 0 at faces whenever cell h >= 0.
#include <cmath>

namespace granflow::shallow {

enum class Limiter { None, Minmod, VanLeer };

/// The limited slope (per cell) from the backward and forward differences a, b.
inline double limitedSlope(Limiter limiter, double a, double b) {
  switch (limiter) {
    case Limiter::None: return 0.0;
    case Limiter::Minmod:
      if (a * b <= 0.0) return 0.0;
      return std::fabs(a) < std::fabs(b) ? a : b;
    case Limiter::VanLeer:
      if (a * b <= 0.0) return 0.0;
      return 2.0 * a * b / (a + b);
  }
  return 0.0;
}

}  // namespace granflow::shallow
