#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_openmp.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "granflow/shallow/Integrator2D.hpp"
#include "granflow/shallow/ShallowError.hpp"
#include "SundialsCheck.hpp"
#include "FastVectorOps.hpp"
#include "ProjectionCallbacks.hpp"
#include "SspTables.hpp"

namespace granflow::shallow {
namespace {


double* data(void* v) { return N_VGetArrayPointer(static_cast<N_Vector>(v)); }

}  // namespace

using Erk2DCallbacks = ProjectionCallbacks<ErkIntegrator2D>;

ErkIntegrator2D::ErkIntegrator2D(ShallowModel2D& model, const std::vector<double>& initial, double t0,
                                 const TimeOptions& options, int threads)
    : model_(model), options_(options), threads_(std::max(1, threads)), t_(t0), lastPost_(t0) {
  if (!isFixedStepMethod(options.method))
    throw ShallowError(std::string("time stepping: 2-D runs use ssprk3, ssprk2 or euler, not ") +
                       timeMethodName(options.method));
  if (!(options.cfl > 0.0 && options.cfl <= 1.0)) throw ShallowError("time stepping: CFL number must be in (0, 1]");
  if (!(options.maxStep > 0.0)) throw ShallowError("time stepping: maximum step must be > 0");
  if (static_cast<int>(initial.size()) != model.size()) throw ShallowError("time stepping: initial state has the wrong size");
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) < 0) throw ShallowError("SUNDIALS SUNContext_Create failed");
  sunctx_ = ctx;
  y_ = newVector(initial);
  stats_.minStep = std::numeric_limits<double>::infinity();
  model_.prepare(t0, data(y_));
  arkode_ = ERKStepCreate(Erk2DCallbacks::rhs, t0, static_cast<N_Vector>(y_), ctx);
  if (!arkode_) throw ShallowError("SUNDIALS ERKStepCreate failed");
  checkSundials(ERKStepSetUserData(arkode_, this), "ERKStepSetUserData");
  checkSundials(ERKStepSetPostprocessStepFn(arkode_, Erk2DCallbacks::post), "ERKStepSetPostprocessStepFn");
  checkSundials(ERKStepSetPostprocessStageFn(arkode_, Erk2DCallbacks::stage), "ERKStepSetPostprocessStageFn");
  checkSundials(ERKStepSetMaxNumSteps(arkode_, -1), "ERKStepSetMaxNumSteps");
  table_ = configureFixedStep(arkode_, options.method, Erk2DCallbacks::noWeights);
}

ErkIntegrator2D::~ErkIntegrator2D() {
  if (arkode_) ERKStepFree(&arkode_);
  if (table_) ARKodeButcherTable_Free(static_cast<ARKodeButcherTable>(table_));
  if (y_) N_VDestroy(static_cast<N_Vector>(y_));
  if (sunctx_) {
    SUNContext ctx = static_cast<SUNContext>(sunctx_);
    SUNContext_Free(&ctx);
  }
}

void* ErkIntegrator2D::newVector(const std::vector<double>& values) const {
  const auto n = static_cast<sunindextype>(values.size());
  SUNContext ctx = static_cast<SUNContext>(sunctx_);
  N_Vector v = threads_ > 1 ? N_VNew_OpenMP(n, threads_, ctx) : N_VNew_Serial(n, ctx);
  if (!v) throw ShallowError("SUNDIALS N_VNew failed");
  // SUNDIALS' fused operations on (off by default); the linear combinations ERKStep uses are
  // then replaced by our own loops (FastVectorOps.hpp).
  checkSundials(threads_ > 1 ? N_VEnableFusedOps_OpenMP(v, SUNTRUE) : N_VEnableFusedOps_Serial(v, SUNTRUE), "N_VEnableFusedOps");
  installFastVectorOps(v, threads_ > 1, true);
  std::copy(values.begin(), values.end(), N_VGetArrayPointer(v));
  return v;
}

const double* ErkIntegrator2D::state() const { return data(y_); }

std::vector<double> ErkIntegrator2D::stateCopy() const {
  const double* p = state();
  return std::vector<double>(p, p + model_.size());
}

double ErkIntegrator2D::step(double tLimit) {
  if (!(tLimit > t_)) throw ShallowError("time stepping: no time left to step");
  const double t0 = t_;
  double dt = model_.stableStep(state(), options_.cfl);
  dt = std::min({dt, options_.maxStep, tLimit - t_});
  checkSundials(ERKStepSetFixedStep(arkode_, dt), "ERKStepSetFixedStep");
  checkSundials(ERKStepSetStopTime(arkode_, tLimit), "ERKStepSetStopTime");
  realtype tret = t_;
  checkSundials(ERKStepEvolve(arkode_, tLimit, static_cast<N_Vector>(y_), &tret, ARK_ONE_STEP), "ERKStepEvolve");
  t_ = tret;
  const double* u = state();
  for (int k = 0; k < model_.size(); ++k)
    if (!std::isfinite(u[k]))
      throw ShallowError("time stepping (2-D): the state is not finite at t = " + std::to_string(t_) + " s");
  std::vector<double> next;
  if (model_.updateActiveSet(u, next)) {
    void* y = newVector(next);
    const int flag = ERKStepResize(arkode_, static_cast<N_Vector>(y), 1.0, t_, nullptr, nullptr);
    if (flag < 0) {
      N_VDestroy(static_cast<N_Vector>(y));
      checkSundials(flag, "ERKStepResize");
    }
    N_VDestroy(static_cast<N_Vector>(y_));
    y_ = y;
    model_.prepare(t_, data(y_));
    ++resizes_;
  }
  stats_.lastStep = t_ - t0;
  stats_.minStep = std::min(stats_.minStep, t_ - t0);
  stats_.maxStep = std::max(stats_.maxStep, t_ - t0);
  return t_ - t0;
}

IntegratorStatistics ErkIntegrator2D::statistics() const {
  IntegratorStatistics s = stats_;
  long nst = 0, nfe = 0;
  checkSundials(ERKStepGetNumSteps(arkode_, &nst), "ERKStepGetNumSteps");
  checkSundials(ERKStepGetNumRhsEvals(arkode_, &nfe), "ERKStepGetNumRhsEvals");
  s.steps = nst;
  s.rhsEvaluations = nfe;
  if (nst == 0) s.minStep = 0.0;
  return s;
}

}  // namespace granflow::shallow
