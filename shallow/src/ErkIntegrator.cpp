#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "granflow/shallow/Integrator.hpp"
#include "granflow/shallow/ShallowError.hpp"
#include "SundialsCheck.hpp"
#include "FastVectorOps.hpp"
#include "ProjectionCallbacks.hpp"
#include "SspTables.hpp"

namespace granflow::shallow {
// SUNDIALS callbacks: user_data is the integrator; the adaptive method adds its CFL stability limit.
struct ErkCallbacks : ProjectionCallbacks<ErkIntegrator> {
  static int stability(N_Vector y, realtype, realtype* hstab, void* self) {
    auto* me = static_cast<ErkIntegrator*>(self);
    *hstab = me->model_.stableStep(N_VGetArrayPointer(y), me->options_.cfl, me->options_.maxStep);
    return 0;
  }
};

namespace {
TimeOptions fixedOptions(TimeMethod method, double cfl, double maxStep) {
  TimeOptions o;
  o.method = method;
  o.cfl = cfl;
  o.maxStep = maxStep;
  return o;
}
}  // namespace

ErkIntegrator::ErkIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0, TimeMethod method,
                             double cfl, double maxStep)
    : ErkIntegrator(model, initial, t0, fixedOptions(method, cfl, maxStep)) {}

ErkIntegrator::ErkIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0,
                             const TimeOptions& options)
    : TimeIntegrator(model, initial, t0, options), lastPost_(t0) {
  if (!isProjectionMethod(options.method)) throw ShallowError("ERKStep: not an explicit projection method");
  N_Vector y = static_cast<N_Vector>(y_);
  // SUNDIALS' fused operations on (off by default); the linear combinations ERKStep uses are
  // then replaced by our own loops (FastVectorOps.hpp).
  checkSundials(N_VEnableFusedOps_Serial(y, SUNTRUE), "N_VEnableFusedOps_Serial");
  installFastVectorOps(y, false, isFixedStepMethod(options.method));
  arkode_ = ERKStepCreate(ErkCallbacks::rhs, t0, y, static_cast<SUNContext>(sunctx_));
  if (!arkode_) throw ShallowError("SUNDIALS ERKStepCreate failed");
  checkSundials(ERKStepSetUserData(arkode_, this), "ERKStepSetUserData");
  checkSundials(ERKStepSetPostprocessStepFn(arkode_, ErkCallbacks::post), "ERKStepSetPostprocessStepFn");
  checkSundials(ERKStepSetPostprocessStageFn(arkode_, ErkCallbacks::stage), "ERKStepSetPostprocessStageFn");
  checkSundials(ERKStepSetMaxNumSteps(arkode_, -1), "ERKStepSetMaxNumSteps");
  if (options.method == TimeMethod::ErkAdaptive) {
    checkSundials(ERKStepSetTableNum(arkode_, ARKODE_BOGACKI_SHAMPINE_4_2_3), "ERKStepSetTableNum");
    checkSundials(ERKStepSStolerances(arkode_, options.relativeTolerance, options.absoluteTolerance), "ERKStepSStolerances");
    checkSundials(ERKStepSetStabilityFn(arkode_, ErkCallbacks::stability, this), "ERKStepSetStabilityFn");
    checkSundials(ERKStepSetMaxStep(arkode_, options.maxStep), "ERKStepSetMaxStep");
  } else {
    table_ = configureFixedStep(arkode_, options.method, ErkCallbacks::noWeights);
  }
}

ErkIntegrator::~ErkIntegrator() {
  if (arkode_) ERKStepFree(&arkode_);
  if (table_) ARKodeButcherTable_Free(static_cast<ARKodeButcherTable>(table_));
}

double ErkIntegrator::step(double tLimit) {
  if (!(tLimit > t_)) throw ShallowError("time stepping: no time left to step");
  const double t0 = t_;
  if (options_.method != TimeMethod::ErkAdaptive) {
    // CFL: (speed + a dt) dt <= cfl ds, with a the acceleration bound within the step.
    const double dt = std::min({model_.stableStep(state(), options_.cfl, options_.maxStep), options_.maxStep, tLimit - t_});
    checkSundials(ERKStepSetFixedStep(arkode_, dt), "ERKStepSetFixedStep");
  }
  checkSundials(ERKStepSetStopTime(arkode_, tLimit), "ERKStepSetStopTime");
  realtype tret = t_;
  {
    // The vector operations cover the model's work range (the active range, less settled
    // cells under fixed steps): they skip the cells that are dry in every vector or settled.
    // The range as the step starts, for the whole step: the post-step projection moves the
    // model's range, and the copy into ARKODE's y_n that follows it must still cover every
    // cell the step changed (a cell the range gains was settled, so each vector holds its
    // value already).
    const ShallowModel::CellRange& work = model_.workRange();
    const ScopedVectorWindow window(VectorWindow{model_.size(), model_.mesh().cells, 2, work.begin, work.end});
    checkSundials(ERKStepEvolve(arkode_, tLimit, static_cast<N_Vector>(y_), &tret, ARK_ONE_STEP), "ERKStepEvolve");
  }
  t_ = tret;
  checkFinite();
  recordStep(t_ - t0);
  return t_ - t0;
}

IntegratorStatistics ErkIntegrator::statistics() const {
  IntegratorStatistics s = stats_;
  long nst = 0, nfe = 0, netf = 0;
  checkSundials(ERKStepGetNumSteps(arkode_, &nst), "ERKStepGetNumSteps");
  checkSundials(ERKStepGetNumRhsEvals(arkode_, &nfe), "ERKStepGetNumRhsEvals");
  checkSundials(ERKStepGetNumErrTestFails(arkode_, &netf), "ERKStepGetNumErrTestFails");
  s.steps = nst;
  s.rhsEvaluations = nfe;
  s.errorTestFailures = netf;
  if (nst == 0) s.minStep = 0.0;
  return s;
}

}  // namespace granflow::shallow
