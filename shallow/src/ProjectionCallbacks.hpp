#pragma once
// The SUNDIALS callbacks of the projection methods, shared by the 1-D and 2-D ERKStep
// integrators (user_data is the integrator; it has model_ and lastPost_): the frictionless
// right-hand side, the friction projection over the step just accepted (post-step), and the
// friction impulse since the step began on every stage value (post-stage), so that the mass
// fluxes of later stages see frictional, not free-fall, velocities (otherwise flows near the
// friction threshold drift by g sin(theta) dt^2 / 2 per step).
#include <nvector/nvector_serial.h>
#include <sundials/sundials_types.h>

namespace granflow::shallow {

template <class Integrator>
struct ProjectionCallbacks {
  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<Integrator*>(self);
    me->model_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
  }
  static int post(realtype t, N_Vector y, void* self) {
    auto* me = static_cast<Integrator*>(self);
    me->model_.applyFriction(t, t - me->lastPost_, N_VGetArrayPointer(y));
    me->lastPost_ = t;
    return 0;
  }
  static int stage(realtype t, N_Vector y, void* self) {
    auto* me = static_cast<Integrator*>(self);
    const double dt = t - me->lastPost_;
    if (dt > 0.0) me->model_.applyFrictionImpulse(dt, N_VGetArrayPointer(y));
    return 0;
  }
  /// Fixed steps have no error control: the error weights ARKODE recomputes from y after every
  /// step are never read (the vectors' WRMS norm is zero, FastVectorOps.hpp), so they are left alone.
  static int noWeights(N_Vector, N_Vector, void*) { return 0; }
};

}  // namespace granflow::shallow
