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

/// The elements of a state vector that a step changes: `blocks` blocks of `blockSize`
/// elements, each changed only in [begin, end), then a tail from blocks * blockSize to `length`
/// (the 1-D state: h and q per cell, then the outflow volume; the range is the model's work
/// range as the step starts).
struct VectorWindow {
  sunindextype length = 0;
  sunindextype blockSize = 0;
  int blocks = 0;
  int begin = 0, end = 0;
};

/// While it lives, the serial operations on this thread touch only the window's elements of
/// vectors of its length. The rest keeps its values: dry cells are zero in every vector (cloned
/// zero-filled and written nowhere else), and a settled cell holds the same state in each vector
/// that carries one, from the last step that updated it. One integrator steps on a thread at a
/// time, so the window is the calling thread's (ERKStepEvolve runs every operation on it).
class ScopedVectorWindow {
 public:
  explicit ScopedVectorWindow(const VectorWindow& window);
  ~ScopedVectorWindow();
  ScopedVectorWindow(const ScopedVectorWindow&) = delete;
  ScopedVectorWindow& operator=(const ScopedVectorWindow&) = delete;

 private:
  const VectorWindow* previous_;
  VectorWindow window_;
};

}  // namespace granflow::shallow
