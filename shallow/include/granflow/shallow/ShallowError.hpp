#pragma once
// The one exception type of the shallow library (no printing, no exit: the app reports it).
#include <stdexcept>
#include <string>

namespace granflow::shallow {

class ShallowError : public std::runtime_error {
 public:
  explicit ShallowError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace granflow::shallow
