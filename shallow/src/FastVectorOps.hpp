#pragma once
// The N_Vector operations ERKStep uses at every fixed step, replaced on the serial and OpenMP
// vectors by tight loops (unrolled for the 2-4 terms of a Runge-Kutta sum, element-wise so that z may alias an input):
// measured on the 1-D solver, SUNDIALS' fused linear combination (an inner loop over the terms
// through a table of pointers) cost as much as the right-hand side. Results are the same
// arithmetic, term by term in the same order.
#include <sundials/sundials_nvector.h>

namespace granflow::shallow {

/// Installs the operations on v (ERKStep's clones copy them). threads > 1: OpenMP loops.
/// fixedStep: also a zero WRMS norm (ARKODE takes it of y after every step only to warn about
/// too much accuracy requested, a test it skips for fixed steps).
void installFastVectorOps(N_Vector v, bool threaded, bool fixedStep);

}  // namespace granflow::shallow
