#pragma once
// The one exception type the flowrule library throws. The library never prints or exits:
// the app turns this into a message and exit status 2.
#include <stdexcept>
#include <string>

namespace granflow::flowrule {

class FlowruleError : public std::runtime_error {
 public:
  explicit FlowruleError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace granflow::flowrule
