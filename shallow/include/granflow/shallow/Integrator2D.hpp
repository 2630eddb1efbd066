#pragma once
// Time integration of the 2-D model through SUNDIALS ERKStep, as the 1-D projection methods
// (Integrator.hpp): the frictionless operator by ssprk3, ssprk2 or euler at the CFL step, the
// friction projection as the post-step (and post-stage) function. After every step the
// active tiles are brought up to date; when they change, the problem is resized
// (ERKStepResize), so SUNDIALS' vector operations also run over the active cells only.
// Vectors are SUNDIALS' OpenMP N_Vector when threads > 1, the serial one otherwise.
//
// Only the fixed-step projection methods run in 2-D: erk_adaptive's WRMS error norm divides by
// the vector length, which the active set changes, and the regularised methods (imex, cvode)
// cannot hold a pile at rest and CVODE cannot be resized.
#include <vector>

#include "granflow/shallow/Integrator.hpp"
#include "granflow/shallow/ShallowModel2D.hpp"

namespace granflow::shallow {

template <class> struct ProjectionCallbacks;

class ErkIntegrator2D {
 public:
  /// Throws ShallowError for a method 2-D does not run (naming the allowed ones).
  ErkIntegrator2D(ShallowModel2D& model, const std::vector<double>& initial, double t0, const TimeOptions& options,
                  int threads = 1);
  ~ErkIntegrator2D();
  ErkIntegrator2D(const ErkIntegrator2D&) = delete;
  ErkIntegrator2D& operator=(const ErkIntegrator2D&) = delete;

  /// One step, not beyond tLimit; returns its size. Throws ShallowError if SUNDIALS fails or
  /// the state stops being finite.
  double step(double tLimit);
  double time() const { return t_; }
  const double* state() const;
  int size() const { return model_.size(); }
  std::vector<double> stateCopy() const;
  const ShallowModel2D& model() const { return model_; }
  IntegratorStatistics statistics() const;
  long resizes() const { return resizes_; }

 private:
  template <class> friend struct ProjectionCallbacks;
  void* newVector(const std::vector<double>& values) const;
  ShallowModel2D& model_;
  TimeOptions options_;
  int threads_;
  double t_, lastPost_;
  IntegratorStatistics stats_;
  long resizes_ = 0;
  void* sunctx_ = nullptr;
  void* y_ = nullptr;
  void* arkode_ = nullptr;
  void* table_ = nullptr;
};

}  // namespace granflow::shallow
