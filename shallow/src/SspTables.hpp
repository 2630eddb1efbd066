#pragma once
// The Butcher tables of the fixed-step projection methods, shared by the 1-D and 2-D
// integrators: Shu-Osher SSPRK(3,3), Heun SSPRK(2,2) and forward Euler (ARKODE 6.4.1 has no
// SSP tables of its own). nullptr for any other method.
#include <arkode/arkode_butcher.h>

#include "granflow/shallow/Integrator.hpp"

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

}  // namespace granflow::shallow
