#include "FluxKernels.hpp"

namespace granflow::shallow {

FaceFlux rusanovFlux(const FaceState& l, const FaceState& r, const FluxParameters& p) {
  return kernels::rusanov(l, r, p);
}

}  // namespace granflow::shallow
