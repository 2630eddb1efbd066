#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "granflow/shallow/Integrator.hpp"
#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {
namespace {

void check(int flag, const char* call) {
  if (flag < 0) throw ShallowError(std::string("SUNDIALS ") + call + " failed with flag " + std::to_string(flag));
}

// Shu-Osher SSPRK(3,3), Heun SSPRK(2,2) and forward Euler as Butcher tables.
ARKodeButcherTable makeTable(TimeMethod m) {
  switch (m) {
    case TimeMethod::SspRk3: {
      const realtype c[] = {0.0, 1.0, 0.5};
      const realtype A[] = {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.25, 0.25, 0.0};
      const realtype b[] = {1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0};
      return ARKodeButcherTable_Create(3, 3, 0, const_cast<realtype*>(c), const_cast<realtype*>(A),
                                       const_cast<realtype*>(b), nullptr);
    }
    case TimeMethod::SspRk2: {
      const realtype c[] = {0.0, 1.0};
      const realtype A[] = {0.0, 0.0, 1.0, 0.0};
      const realtype b[] = {0.5, 0.5};
      return ARKodeButcherTable_Create(2, 2, 0, const_cast<realtype*>(c), const_cast<realtype*>(A),
                                       const_cast<realtype*>(b), nullptr);
    }
    case TimeMethod::ForwardEuler: {
      const realtype c[] = {0.0};
      const realtype A[] = {0.0};
      const realtype b[] = {1.0};
      return ARKodeButcherTable_Create(1, 1, 0, const_cast<realtype*>(c), const_cast<realtype*>(A),
                                       const_cast<realtype*>(b), nullptr);
    }
  }
  return nullptr;
}

}  // namespace

TimeMethod parseTimeMethod(const std::string& name) {
  if (name == "ssprk3") return TimeMethod::SspRk3;
  if (name == "ssprk2") return TimeMethod::SspRk2;
  if (name == "euler") return TimeMethod::ForwardEuler;
  throw ShallowError("unknown time method '" + name + "' (allowed: ssprk3, ssprk2, euler)");
}

const char* timeMethodName(TimeMethod m) {
  switch (m) {
    case TimeMethod::SspRk3: return "ssprk3";
    case TimeMethod::SspRk2: return "ssprk2";
    case TimeMethod::ForwardEuler: return "euler";
  }
  return "?";
}

// SUNDIALS callbacks: user_data is the integrator.
struct ErkCallbacks {
  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<ErkIntegrator*>(self);
    me->model_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
  }
  static int post(realtype t, N_Vector y, void* self) {
    auto* me = static_cast<ErkIntegrator*>(self);
    me->model_.applyFriction(t, me->currentStep_, N_VGetArrayPointer(y));
    return 0;
  }
};

ErkIntegrator::ErkIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0, TimeMethod method,
                             double cfl, double maxStep)
    : model_(model), t_(t0), cfl_(cfl), maxStep_(maxStep) {
  if (!(cfl > 0.0 && cfl <= 1.0)) throw ShallowError("time stepping: CFL number must be in (0, 1]");
  if (!(maxStep > 0.0)) throw ShallowError("time stepping: maximum step must be > 0");
  if (static_cast<int>(initial.size()) != model.size()) throw ShallowError("time stepping: initial state has the wrong size");
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  sunctx_ = ctx;
  N_Vector y = N_VNew_Serial(static_cast<sunindextype>(initial.size()), ctx);
  if (!y) throw ShallowError("SUNDIALS N_VNew_Serial failed");
  y_ = y;
  std::copy(initial.begin(), initial.end(), N_VGetArrayPointer(y));
  model_.prepare(t0, N_VGetArrayPointer(y));
  arkode_ = ERKStepCreate(ErkCallbacks::rhs, t0, y, ctx);
  if (!arkode_) throw ShallowError("SUNDIALS ERKStepCreate failed");
  check(ERKStepSetUserData(arkode_, this), "ERKStepSetUserData");
  ARKodeButcherTable table = makeTable(method);
  if (!table) throw ShallowError("SUNDIALS ARKodeButcherTable_Create failed");
  table_ = table;
  check(ERKStepSetTable(arkode_, table), "ERKStepSetTable");
  check(ERKStepSetPostprocessStepFn(arkode_, ErkCallbacks::post), "ERKStepSetPostprocessStepFn");
  check(ERKStepSetMaxNumSteps(arkode_, -1), "ERKStepSetMaxNumSteps");
  stats_.minStep = std::numeric_limits<double>::infinity();
}

ErkIntegrator::~ErkIntegrator() {
  if (arkode_) ERKStepFree(&arkode_);
  if (table_) ARKodeButcherTable_Free(static_cast<ARKodeButcherTable>(table_));
  if (y_) N_VDestroy(static_cast<N_Vector>(y_));
  if (sunctx_) {
    SUNContext ctx = static_cast<SUNContext>(sunctx_);
    SUNContext_Free(&ctx);
  }
}

const double* ErkIntegrator::state() const { return N_VGetArrayPointer(static_cast<N_Vector>(y_)); }

std::vector<double> ErkIntegrator::stateCopy() const {
  const double* p = state();
  return std::vector<double>(p, p + model_.size());
}

double ErkIntegrator::step(double tLimit) {
  const double speed = model_.maxWaveSpeed(state());
  double dt = speed > 0.0 ? cfl_ * model_.mesh().ds / speed : maxStep_;
  dt = std::min(dt, maxStep_);
  if (t_ + dt > tLimit) dt = tLimit - t_;
  if (!(dt > 0.0)) throw ShallowError("time stepping: no time left to step");
  currentStep_ = dt;
  check(ERKStepSetFixedStep(arkode_, dt), "ERKStepSetFixedStep");
  check(ERKStepSetStopTime(arkode_, t_ + dt), "ERKStepSetStopTime");
  realtype tret = t_;
  check(ERKStepEvolve(arkode_, t_ + dt, static_cast<N_Vector>(y_), &tret, ARK_ONE_STEP), "ERKStepEvolve");
  t_ = tret;
  const double* u = state();
  for (int k = 0; k < model_.size(); ++k)
    if (!std::isfinite(u[k]))
      throw ShallowError("time stepping: the state is not finite at t = " + std::to_string(t_) + " s (cell " +
                         std::to_string(k % model_.mesh().cells) + ")");
  stats_.lastStep = dt;
  stats_.minStep = std::min(stats_.minStep, dt);
  stats_.maxStep = std::max(stats_.maxStep, dt);
  return dt;
}

IntegratorStatistics ErkIntegrator::statistics() const {
  IntegratorStatistics s = stats_;
  long nst = 0, nfe = 0;
  ERKStepGetNumSteps(arkode_, &nst);
  ERKStepGetNumRhsEvals(arkode_, &nfe);
  s.steps = nst;
  s.rhsEvaluations = nfe;
  if (nst == 0) s.minStep = 0.0;
  return s;
}

}  // namespace granflow::shallow
