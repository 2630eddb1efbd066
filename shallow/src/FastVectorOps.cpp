#include "FastVectorOps.hpp"

#include <nvector/nvector_openmp.h>
#include <nvector/nvector_serial.h>

#include <algorithm>

namespace granflow::shallow {
namespace {

thread_local const VectorWindow* tWindow = nullptr;

// One element-wise loop, threaded or not. A serial vector must not enter OpenMP at all: an
// `if (false)` parallel region still goes through libgomp, which measured as a tenth of the
// 1-D runs of `granflow compare` (run on their own threads).
template <bool Threaded, class Body>
inline void forEach(sunindextype n, Body body) {
  if constexpr (Threaded) {
#pragma omp parallel for schedule(static)
    for (sunindextype i = 0; i < n; ++i) body(i);
  } else {
    const VectorWindow* w = tWindow;
    if (w && w->length == n) {
      for (int b = 0; b < w->blocks; ++b) {
        const sunindextype lo = b * w->blockSize + w->begin, hi = b * w->blockSize + w->end;
#pragma omp simd
        for (sunindextype i = lo; i < hi; ++i) body(i);
      }
      for (sunindextype i = w->blocks * w->blockSize; i < n; ++i) body(i);
      return;
    }
#pragma omp simd
    for (sunindextype i = 0; i < n; ++i) body(i);
  }
}

// Serial and OpenMP vectors keep their data behind N_VGetArrayPointer and their length behind
// N_VGetLength; nothing else of their content is touched here.
inline double* data(N_Vector v) { return N_VGetArrayPointer(v); }
inline sunindextype length(N_Vector v) { return N_VGetLength(v); }

template <bool Threaded>
int linearCombination(int nvec, realtype* c, N_Vector* X, N_Vector z) {
  const sunindextype n = length(z);
  double* zd = data(z);
  const double* x0 = data(X[0]);
  if (nvec == 1) {
    forEach<Threaded>(n, [&](sunindextype i) { zd[i] = c[0] * x0[i]; });
    return 0;
  }
  const double* x1 = data(X[1]);
  if (nvec == 2) {
    forEach<Threaded>(n, [&](sunindextype i) { zd[i] = c[0] * x0[i] + c[1] * x1[i]; });
    return 0;
  }
  const double* x2 = data(X[2]);
  if (nvec == 3) {
    forEach<Threaded>(n, [&](sunindextype i) { zd[i] = c[0] * x0[i] + c[1] * x1[i] + c[2] * x2[i]; });
    return 0;
  }
  const double* x3 = data(X[3]);
  if (nvec == 4) {
    forEach<Threaded>(n, [&](sunindextype i) { zd[i] = c[0] * x0[i] + c[1] * x1[i] + c[2] * x2[i] + c[3] * x3[i]; });
    return 0;
  }
  forEach<Threaded>(n, [&](sunindextype i) {
    double s = c[0] * data(X[0])[i];
    for (int k = 1; k < nvec; ++k) s += c[k] * data(X[k])[i];
    zd[i] = s;
  });
  return 0;
}

template <bool Threaded>
void linearSum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const sunindextype n = length(z);
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);  // may alias x or y
  forEach<Threaded>(n, [&](sunindextype i) { zd[i] = a * xd[i] + b * yd[i]; });
}

template <bool Threaded>
void scale(realtype c, N_Vector x, N_Vector z) {
  const sunindextype n = length(z);
  const double* xd = data(x);
  double* zd = data(z);
  forEach<Threaded>(n, [&](sunindextype i) { zd[i] = c * xd[i]; });
}

realtype noNorm(N_Vector, N_Vector) { return 0.0; }

// Clones start as zeros (SUNDIALS leaves them uninitialised): outside a window nothing writes them.
N_Vector cloneZeroed(N_Vector w) {
  N_Vector v = N_VClone_Serial(w);
  if (v) std::fill(data(v), data(v) + length(v), 0.0);
  return v;
}

}  // namespace

void installFastVectorOps(N_Vector v, bool threaded, bool fixedStep) {
  if (threaded) {
    v->ops->nvlinearcombination = linearCombination<true>;
    v->ops->nvlinearsum = linearSum<true>;
    v->ops->nvscale = scale<true>;
  } else {
    v->ops->nvlinearcombination = linearCombination<false>;
    v->ops->nvlinearsum = linearSum<false>;
    v->ops->nvscale = scale<false>;
    v->ops->nvclone = cloneZeroed;
  }
  if (fixedStep) v->ops->nvwrmsnorm = noNorm;
}

ScopedVectorWindow::ScopedVectorWindow(const VectorWindow& window) : previous_(tWindow), window_(window) {
  tWindow = &window_;
}

ScopedVectorWindow::~ScopedVectorWindow() { tWindow = previous_; }

}  // namespace granflow::shallow
