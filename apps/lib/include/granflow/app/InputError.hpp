#pragma once
// Errors in what the user gave us (scene files, tables, command-line values). The app prints
// the message and exits with status 2; nothing is written.
#include <stdexcept>
#include <string>

namespace granflow::app {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// Exit status for bad input and failed runs.
inline constexpr int kExitInputError = 2;

}  // namespace granflow::app
