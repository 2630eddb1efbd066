// The regularised-friction methods: ARKStep IMEX (implicit friction) and CVODE BDF.
#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <algorithm>
#include <cmath>

#include "granflow/shallow/Integrator.hpp"
#include "granflow/shallow/ShallowError.hpp"
#include "SundialsCheck.hpp"

namespace granflow::shallow {
namespace {
}  // namespace

struct RegularisedCallbacks {
  static int explicitPart(realtype t, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<ImexIntegrator*>(self);
    me->model_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
  }
  static int implicitPart(realtype, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<ImexIntegrator*>(self);
    me->model_.regularisedFriction(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), me->options_.regularisationVelocity);
    return 0;
  }
  static int imexStability(N_Vector y, realtype, realtype* hstab, void* self) {
    auto* me = static_cast<ImexIntegrator*>(self);
    const double speed = me->model_.maxWaveSpeed(N_VGetArrayPointer(y));
    *hstab = speed > 0.0 ? me->options_.cfl * me->model_.mesh().ds / speed : me->options_.maxStep;
    return 0;
  }
  static int total(realtype t, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<CvodeIntegrator*>(self);
    double* out = N_VGetArrayPointer(ydot);
    me->model_.rhs(t, N_VGetArrayPointer(y), out);
    me->model_.regularisedFriction(N_VGetArrayPointer(y), me->work_.data(), me->options_.regularisationVelocity);
    for (int k = 0; k < me->model_.size(); ++k) out[k] += me->work_[static_cast<std::size_t>(k)];
    return 0;
  }
};

ImexIntegrator::ImexIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0,
                               const TimeOptions& options)
    : TimeIntegrator(model, initial, t0, options) {
  N_Vector y = static_cast<N_Vector>(y_);
  SUNContext ctx = static_cast<SUNContext>(sunctx_);
  arkode_ = ARKStepCreate(RegularisedCallbacks::explicitPart, RegularisedCallbacks::implicitPart, t0, y, ctx);
  if (!arkode_) throw ShallowError("SUNDIALS ARKStepCreate failed");
  checkSundials(ARKStepSetUserData(arkode_, this), "ARKStepSetUserData");
  checkSundials(ARKStepSStolerances(arkode_, options.relativeTolerance, options.absoluteTolerance), "ARKStepSStolerances");
  SUNLinearSolver ls = SUNLinSol_SPGMR(y, SUN_PREC_NONE, 10, ctx);
  if (!ls) throw ShallowError("SUNDIALS SUNLinSol_SPGMR failed");
  solver_ = ls;
  checkSundials(ARKStepSetLinearSolver(arkode_, ls, nullptr), "ARKStepSetLinearSolver");
  checkSundials(ARKStepSetStabilityFn(arkode_, RegularisedCallbacks::imexStability, this), "ARKStepSetStabilityFn");
  checkSundials(ARKStepSetMaxStep(arkode_, options.maxStep), "ARKStepSetMaxStep");
  checkSundials(ARKStepSetMaxNumSteps(arkode_, -1), "ARKStepSetMaxNumSteps");
}

ImexIntegrator::~ImexIntegrator() {
  if (arkode_) ARKStepFree(&arkode_);
  if (solver_) SUNLinSolFree(static_cast<SUNLinearSolver>(solver_));
}

double ImexIntegrator::step(double tLimit) {
  if (!(tLimit > t_)) throw ShallowError("time stepping: no time left to step");
  const double t0 = t_;
  checkSundials(ARKStepSetStopTime(arkode_, tLimit), "ARKStepSetStopTime");
  realtype tret = t_;
  checkSundials(ARKStepEvolve(arkode_, tLimit, static_cast<N_Vector>(y_), &tret, ARK_ONE_STEP), "ARKStepEvolve");
  t_ = tret;
  clampNegativeDepths();
  checkFinite();
  recordStep(t_ - t0);
  return t_ - t0;
}

IntegratorStatistics ImexIntegrator::statistics() const {
  IntegratorStatistics s = stats_;
  long nst = 0, nfe = 0, nfi = 0, nni = 0, nli = 0, netf = 0;
  checkSundials(ARKStepGetNumSteps(arkode_, &nst), "ARKStepGetNumSteps");
  checkSundials(ARKStepGetNumRhsEvals(arkode_, &nfe, &nfi), "ARKStepGetNumRhsEvals");
  checkSundials(ARKStepGetNumNonlinSolvIters(arkode_, &nni), "ARKStepGetNumNonlinSolvIters");
  checkSundials(ARKStepGetNumLinIters(arkode_, &nli), "ARKStepGetNumLinIters");
  checkSundials(ARKStepGetNumErrTestFails(arkode_, &netf), "ARKStepGetNumErrTestFails");
  s.steps = nst;
  s.rhsEvaluations = nfe;
  s.implicitRhsEvaluations = nfi;
  s.nonlinearIterations = nni;
  s.linearIterations = nli;
  s.errorTestFailures = netf;
  if (nst == 0) s.minStep = 0.0;
  return s;
}

CvodeIntegrator::CvodeIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0,
                                 const TimeOptions& options)
    : TimeIntegrator(model, initial, t0, options), work_(static_cast<std::size_t>(model.size()), 0.0) {
  N_Vector y = static_cast<N_Vector>(y_);
  SUNContext ctx = static_cast<SUNContext>(sunctx_);
  cvode_ = CVodeCreate(CV_BDF, ctx);
  if (!cvode_) throw ShallowError("SUNDIALS CVodeCreate failed");
  checkSundials(CVodeInit(cvode_, RegularisedCallbacks::total, t0, y), "CVodeInit");
  checkSundials(CVodeSetUserData(cvode_, this), "CVodeSetUserData");
  checkSundials(CVodeSStolerances(cvode_, options.relativeTolerance, options.absoluteTolerance), "CVodeSStolerances");
  SUNLinearSolver ls = SUNLinSol_SPGMR(y, SUN_PREC_NONE, 10, ctx);
  if (!ls) throw ShallowError("SUNDIALS SUNLinSol_SPGMR failed");
  solver_ = ls;
  checkSundials(CVodeSetLinearSolver(cvode_, ls, nullptr), "CVodeSetLinearSolver");
  checkSundials(CVodeSetMaxStep(cvode_, options.maxStep), "CVodeSetMaxStep");
  checkSundials(CVodeSetMaxNumSteps(cvode_, -1), "CVodeSetMaxNumSteps");
}

CvodeIntegrator::~CvodeIntegrator() {
  if (cvode_) CVodeFree(&cvode_);
  if (solver_) SUNLinSolFree(static_cast<SUNLinearSolver>(solver_));
}

double CvodeIntegrator::step(double tLimit) {
  if (!(tLimit > t_)) throw ShallowError("time stepping: no time left to step");
  const double t0 = t_;
  checkSundials(CVodeSetStopTime(cvode_, tLimit), "CVodeSetStopTime");
  realtype tret = t_;
  checkSundials(CVode(cvode_, tLimit, static_cast<N_Vector>(y_), &tret, CV_ONE_STEP), "CVode");
  t_ = tret;
  clampNegativeDepths();
  checkFinite();
  recordStep(t_ - t0);
  return t_ - t0;
}

IntegratorStatistics CvodeIntegrator::statistics() const {
  IntegratorStatistics s = stats_;
  long nst = 0, nfe = 0, nfeLS = 0, nni = 0, nli = 0, netf = 0;
  checkSundials(CVodeGetNumSteps(cvode_, &nst), "CVodeGetNumSteps");
  checkSundials(CVodeGetNumRhsEvals(cvode_, &nfe), "CVodeGetNumRhsEvals");
  checkSundials(CVodeGetNumLinRhsEvals(cvode_, &nfeLS), "CVodeGetNumLinRhsEvals");
  checkSundials(CVodeGetNumNonlinSolvIters(cvode_, &nni), "CVodeGetNumNonlinSolvIters");
  checkSundials(CVodeGetNumLinIters(cvode_, &nli), "CVodeGetNumLinIters");
  checkSundials(CVodeGetNumErrTestFails(cvode_, &netf), "CVodeGetNumErrTestFails");
  s.steps = nst;
  s.rhsEvaluations = nfe + nfeLS;
  s.nonlinearIterations = nni;
  s.linearIterations = nli;
  s.errorTestFailures = netf;
  if (nst == 0) s.minStep = 0.0;
  return s;
}

}  // namespace granflow::shallow
