#pragma once
// Time integration of the shallow model through SUNDIALS ARKODE (6.4.1, ERKStep).
//
// Default: the three-stage, third-order strong-stability-preserving Runge-Kutta method
// (Shu & Osher), given to ERKStep as our own Butcher table, at a fixed step chosen before
// every step from the CFL condition; friction is applied by the projection as ERKStep's
// post-step function. A post-step projection bypasses ARKODE's error estimate, which is
// why the step is fixed (CFL) rather than adaptive here; SSP keeps h >= 0 for CFL <= 1/2
// with the MUSCL scheme.
#include <string>
#include <vector>

#include "granflow/shallow/ShallowModel.hpp"

namespace granflow::shallow {

enum class TimeMethod { SspRk3, SspRk2, ForwardEuler };
TimeMethod parseTimeMethod(const std::string& name);  ///< ssprk3, ssprk2, euler
const char* timeMethodName(TimeMethod m);

struct IntegratorStatistics {
  long steps = 0;
  long rhsEvaluations = 0;
  double lastStep = 0.0;
  double minStep = 0.0;
  double maxStep = 0.0;
};

class ErkIntegrator {
 public:
  /// `cfl` in (0, 1]; steps never exceed maxStep (s).
  ErkIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0, TimeMethod method,
                double cfl, double maxStep);
  ~ErkIntegrator();
  ErkIntegrator(const ErkIntegrator&) = delete;
  ErkIntegrator& operator=(const ErkIntegrator&) = delete;

  /// One CFL step, shortened so as not to pass tLimit. Returns the step size. Throws
  /// ShallowError with the SUNDIALS flag if a call fails or the state stops being finite.
  double step(double tLimit);
  double time() const { return t_; }
  const double* state() const;
  std::vector<double> stateCopy() const;
  IntegratorStatistics statistics() const;
  const ShallowModel& model() const { return model_; }

 private:
  ShallowModel& model_;
  double t_, cfl_, maxStep_;
  double currentStep_ = 0.0;
  IntegratorStatistics stats_;
  void* sunctx_ = nullptr;   // SUNContext
  void* arkode_ = nullptr;
  void* y_ = nullptr;        // N_Vector
  void* table_ = nullptr;    // ARKodeButcherTable
  friend struct ErkCallbacks;
};

}  // namespace granflow::shallow
