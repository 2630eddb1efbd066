#pragma once
// Time integration of the shallow model through SUNDIALS 6.4.1.
//
// Two families, selectable in a scene ([numerics] method):
//  * projection methods (ERKStep): the frictionless operator by an explicit Runge-Kutta
//    method, then the friction projection as ERKStep's post-step function. This stops
//    material exactly and keeps friction-held rest states exactly.
//      ssprk3 (default), ssprk2, euler: our own Butcher tables (SSPRK(3,3) of Shu & Osher,
//        Heun, Euler) at a fixed step set before every step from the CFL condition;
//      erk_adaptive: ERKStep's adaptive Bogacki-Shampine 3(2) pair with a CFL stability
//        function. The projection bypasses ARKODE's error estimate (it acts between steps),
//        which `granflow bench shallow` measures rather than assumes.
//  * regularised methods: friction as a smooth right-hand side
//        dq/dt = -mu_b N h u / sqrt(u^2 + eps^2)      (eps: regularisation velocity)
//      imex: ARKStep, explicit hyperbolic part, implicit friction (Newton + matrix-free GMRES);
//      cvode: CVODE BDF on the whole right-hand side (Newton + GMRES), for comparison.
//    A regularised law cannot hold material at rest: it creeps at speeds of order eps
//    (measured by the bench and the tests).
#include <memory>
#include <string>
#include <vector>

#include "granflow/shallow/ShallowModel.hpp"

namespace granflow::shallow {

template <class> struct ProjectionCallbacks;

enum class TimeMethod { SspRk3, SspRk2, ForwardEuler, ErkAdaptive, Imex, Cvode };
TimeMethod parseTimeMethod(const std::string& name);  ///< ssprk3, ssprk2, euler, erk_adaptive, imex, cvode
const char* timeMethodName(TimeMethod m);
const std::vector<std::string>& timeMethodNames();
bool isProjectionMethod(TimeMethod m);
/// ssprk3, ssprk2, euler: a fixed CFL step, no error control (the only methods 2-D runs).
bool isFixedStepMethod(TimeMethod m);

struct TimeOptions {
  TimeMethod method = TimeMethod::SspRk3;
  double cfl = 0.45;          ///< fixed-step methods; stability limit of the adaptive ones
  double maxStep = 0.05;      ///< s
  double relativeTolerance = 1e-4;  ///< adaptive methods
  double absoluteTolerance = 1e-8;  ///< adaptive methods, in the state's units (m, m^2/s)
  double regularisationVelocity = 1e-3;  ///< m/s, imex and cvode
  /// Fixed-step methods work only on the cells that may hold material
  /// (ShallowModel::trackActiveRange); off: every cell, with bitwise the same results.
  bool activeRange = true;
  /// Fixed-step methods leave the settled cells of a held deposit out of each step
  /// (ShallowModel::workRange); off: they take part, with bitwise the same results.
  bool skipSettled = true;
};

struct IntegratorStatistics {
  long steps = 0;
  long rhsEvaluations = 0;          ///< explicit (or total, CVODE) right-hand sides
  long implicitRhsEvaluations = 0;  ///< imex
  long nonlinearIterations = 0, linearIterations = 0, errorTestFailures = 0;
  double lastStep = 0.0, minStep = 0.0, maxStep = 0.0;
};

class TimeIntegrator {
 public:
  virtual ~TimeIntegrator();
  TimeIntegrator(const TimeIntegrator&) = delete;
  TimeIntegrator& operator=(const TimeIntegrator&) = delete;

  /// One step, not beyond tLimit. Returns its size. Throws ShallowError (with the SUNDIALS
  /// flag) if a call fails or the state stops being finite.
  virtual double step(double tLimit) = 0;
  virtual IntegratorStatistics statistics() const = 0;
  double time() const { return t_; }
  const double* state() const;
  std::vector<double> stateCopy() const;
  const ShallowModel& model() const { return model_; }
  TimeMethod method() const { return options_.method; }

 protected:
  TimeIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0, const TimeOptions& options);
  void checkFinite() const;
  void recordStep(double dt);
  /// Regularised methods: a depth driven a hair below zero by round-off is set to zero (with
  /// its discharge); the volume balance in the output shows what that cost.
  void clampNegativeDepths();
  ShallowModel& model_;
  TimeOptions options_;
  double t_;
  IntegratorStatistics stats_;
  void* sunctx_ = nullptr;  // SUNContext
  void* y_ = nullptr;       // N_Vector
};

/// Builds the integrator of options.method.
std::unique_ptr<TimeIntegrator> makeIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0,
                                               const TimeOptions& options);

/// ERKStep: fixed CFL step (ssprk3, ssprk2, euler) or adaptive (erk_adaptive); friction by
/// the post-step projection.
class ErkIntegrator final : public TimeIntegrator {
 public:
  ErkIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0, const TimeOptions& options);
  /// Fixed-step shorthand.
  ErkIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0, TimeMethod method, double cfl,
                double maxStep);
  ~ErkIntegrator() override;
  double step(double tLimit) override;
  IntegratorStatistics statistics() const override;

 private:
  friend struct ErkCallbacks;
  template <class> friend struct ProjectionCallbacks;
  void* arkode_ = nullptr;
  void* table_ = nullptr;
  double lastPost_ = 0.0;  // time of the last post-step projection
};

/// ARKStep IMEX with implicit regularised friction.
class ImexIntegrator final : public TimeIntegrator {
 public:
  ImexIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0, const TimeOptions& options);
  ~ImexIntegrator() override;
  double step(double tLimit) override;
  IntegratorStatistics statistics() const override;

 private:
  friend struct RegularisedCallbacks;
  void* arkode_ = nullptr;
  void* solver_ = nullptr;  // SUNLinearSolver
};

/// CVODE BDF on hyperbolic operator + regularised friction.
class CvodeIntegrator final : public TimeIntegrator {
 public:
  CvodeIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0, const TimeOptions& options);
  ~CvodeIntegrator() override;
  double step(double tLimit) override;
  IntegratorStatistics statistics() const override;

 private:
  friend struct RegularisedCallbacks;
  void* cvode_ = nullptr;
  void* solver_ = nullptr;
  std::vector<double> work_;
};

}  // namespace granflow::shallow
