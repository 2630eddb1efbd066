#pragma once
// a b + c written out for loops whose vector body and scalar remainder must give the same bits:
// left to -ffp-contract=fast, GCC chooses which products to fuse into FMAs, and it may choose
// differently in the two (measured on the rods' force gather, 2026-12-25).
#include <cmath>

namespace granflow::dem {

/// a b + c, rounded once where the build has FMA instructions (x86-64-v3), else twice.
[[gnu::always_inline]] inline double mulAdd(double a, double b, double c) {
#ifdef __FP_FAST_FMA
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

}  // namespace granflow::dem
