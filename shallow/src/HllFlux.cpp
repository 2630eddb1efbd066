#include "FluxKernels.hpp"

namespace granflow::shallow {

FaceFlux hllFlux(const FaceState& l, const FaceState& r, const FluxParameters& p) { return kernels::hll(l, r, p); }

}  // namespace granflow::shallow
