#pragma once
// The Butcher tables of the fixed-step projection methods, shared by the 1-D and 2-D
// integrators: Shu-Osher SSPRK(3,3), Heun SSPRK(2,2) and forward Euler (ARKODE 6.4.1 has no
// SSP tables of its own). nullptr for any other method.
#include <arkode/arkode_butcher.h>
#include <arkode/arkode_erkstep.h>


#include "granflow/shallow/Integrator.hpp"
#include "granflow/shallow/ShallowError.hpp"
#include "SundialsCheck.hpp"

namespace granflow::shallow {

inline ARKodeButcherTable makeSspTable(TimeMethod m) {
  switch (m) {
    case TimeMethod::SspRk3: {
      realtype c[] = {0.0, 1.0, 0.5};
      realtype A[] = {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.25, 0.25, 0.0};
      realtype b[] = {1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0};
      return ARKodeButcherTable_Create(3, 3, 0, c, A, b, nullptr);
    }
    case TimeMethod::SspRk2: {
      realtype c[] = {0.0, 1.0};
      realtype A[] = {0.0, 0.0, 1.0, 0.0};
      realtype b[] = {0.5, 0.5};
      return ARKodeButcherTable_Create(2, 2, 0, c, A, b, nullptr);
    }
    case TimeMethod::ForwardEuler: {
      realtype c[] = {0.0};
      realtype A[] = {0.0};
      realtype b[] = {1.0};
      return ARKodeButcherTable_Create(1, 1, 0, c, A, b, nullptr);
    }
    default: return nullptr;
  }
}

/// An ERKStep set up for a fixed-step projection method: its table, no error weights (nothing
/// reads them at fixed steps), the cheapest interpolant (the runs step to their output times).
/// Returns the table, which the caller frees after ERKStepFree.
inline ARKodeButcherTable configureFixedStep(void* arkode, TimeMethod m, ARKEwtFn noWeights) {
  checkSundials(ERKStepWFtolerances(arkode, noWeights), "ERKStepWFtolerances");
  checkSundials(ERKStepSetInterpolantType(arkode, ARK_INTERP_LAGRANGE), "ERKStepSetInterpolantType");
  checkSundials(ERKStepSetInterpolantDegree(arkode, 0), "ERKStepSetInterpolantDegree");
  ARKodeButcherTable table = makeSspTable(m);
  if (!table) throw ShallowError("SUNDIALS ARKodeButcherTable_Create failed");
  const int flag = ERKStepSetTable(arkode, table);
  if (flag < 0) ARKodeButcherTable_Free(table);
  checkSundials(flag, "ERKStepSetTable");
  return table;
}

}  // namespace granflow::shallow
