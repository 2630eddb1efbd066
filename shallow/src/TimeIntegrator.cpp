#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "granflow/shallow/Integrator.hpp"
#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {

namespace {
const std::vector<std::string> kNames{"ssprk3", "ssprk2", "euler", "erk_adaptive", "imex", "cvode"};
}

const std::vector<std::string>& timeMethodNames() { return kNames; }

TimeMethod parseTimeMethod(const std::string& name) {
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (kNames[i] == name) return static_cast<TimeMethod>(i);
  throw ShallowError("unknown time method '" + name + "' (allowed: ssprk3, ssprk2, euler, erk_adaptive, imex, cvode)");
}

const char* timeMethodName(TimeMethod m) { return kNames[static_cast<std::size_t>(m)].c_str(); }

bool isProjectionMethod(TimeMethod m) { return m != TimeMethod::Imex && m != TimeMethod::Cvode; }

bool isFixedStepMethod(TimeMethod m) {
  return m == TimeMethod::SspRk3 || m == TimeMethod::SspRk2 || m == TimeMethod::ForwardEuler;
}

TimeIntegrator::TimeIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0,
                               const TimeOptions& options)
    : model_(model), options_(options), t_(t0) {
  if (!(options.cfl > 0.0 && options.cfl <= 1.0)) throw ShallowError("time stepping: CFL number must be in (0, 1]");
  if (!(options.maxStep > 0.0)) throw ShallowError("time stepping: maximum step must be > 0");
  if (!(options.relativeTolerance > 0.0) || !(options.absoluteTolerance > 0.0))
    throw ShallowError("time stepping: tolerances must be > 0");
  if (static_cast<int>(initial.size()) != model.size()) throw ShallowError("time stepping: initial state has the wrong size");
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) < 0) throw ShallowError("SUNDIALS SUNContext_Create failed");
  sunctx_ = ctx;
  N_Vector y = N_VNew_Serial(static_cast<sunindextype>(initial.size()), ctx);
  if (!y) throw ShallowError("SUNDIALS N_VNew_Serial failed");
  y_ = y;
  std::copy(initial.begin(), initial.end(), N_VGetArrayPointer(y));
  stats_.minStep = std::numeric_limits<double>::infinity();
  model_.setRestClassification(isProjectionMethod(options.method));
  model_.setSettledSkipping(options.skipSettled && isFixedStepMethod(options.method));
  // Prepares the initial state. Explicit fixed steps move material by one cell per step at
  // most: only those track the wet range (error-controlled and implicit methods take norms and
  // solves over the whole vector).
  model_.trackActiveRange(options.activeRange && isFixedStepMethod(options.method), t0, N_VGetArrayPointer(y));
}

TimeIntegrator::~TimeIntegrator() {
  if (y_) N_VDestroy(static_cast<N_Vector>(y_));
  if (sunctx_) {
    SUNContext ctx = static_cast<SUNContext>(sunctx_);
    SUNContext_Free(&ctx);
  }
}

const double* TimeIntegrator::state() const { return N_VGetArrayPointer(static_cast<N_Vector>(y_)); }

std::vector<double> TimeIntegrator::stateCopy() const {
  const double* p = state();
  return std::vector<double>(p, p + model_.size());
}

void TimeIntegrator::checkFinite() const {
  const double* u = state();
  const int n = model_.mesh().cells;
  auto check = [&](int e) {
    if (!std::isfinite(u[e]))
      throw ShallowError("time stepping (" + std::string(timeMethodName(options_.method)) +
                         "): the state is not finite at t = " + std::to_string(t_) + " s (cell " +
                         std::to_string(e % n) + ")");
  };
  const ShallowModel::CellRange& active = model_.activeRange();  // zero outside it
  for (int i = active.begin; i < active.end; ++i) {
    check(i);
    check(n + i);
  }
  check(2 * n);
}

void TimeIntegrator::clampNegativeDepths() {
  double* u = N_VGetArrayPointer(static_cast<N_Vector>(y_));
  const int n = model_.mesh().cells;
  for (int i = 0; i < n; ++i)
    if (u[i] < 0.0) {
      u[i] = 0.0;
      u[n + i] = 0.0;
    }
}

void TimeIntegrator::recordStep(double dt) {
  stats_.lastStep = dt;
  stats_.minStep = std::min(stats_.minStep, dt);
  stats_.maxStep = std::max(stats_.maxStep, dt);
}

std::unique_ptr<TimeIntegrator> makeIntegrator(ShallowModel& model, const std::vector<double>& initial, double t0,
                                               const TimeOptions& options) {
  switch (options.method) {
    case TimeMethod::Imex: return std::make_unique<ImexIntegrator>(model, initial, t0, options);
    case TimeMethod::Cvode: return std::make_unique<CvodeIntegrator>(model, initial, t0, options);
    default: return std::make_unique<ErkIntegrator>(model, initial, t0, options);
  }
}

}  // namespace granflow::shallow
