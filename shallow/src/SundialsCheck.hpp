#pragma once
// One check for every SUNDIALS call of the integrators: a negative flag becomes a ShallowError
// naming the call and the flag.
#include <string>

#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {

inline void checkSundials(int flag, const char* call) {
  if (flag < 0) throw ShallowError(std::string("SUNDIALS ") + call + " failed with flag " + std::to_string(flag));
}

}  // namespace granflow::shallow
