#pragma once
// The one exception type of the shallow library (no printing, no exit: the app reports it).
#include <cstddef>
#include <stdexcept>
#include <string>

namespace granflow::shallow {

class ShallowError : public std::runtime_error {
 public:
  explicit ShallowError(const std::string& what) : std::runtime_error(what) {}
};

/// A terrain profile's point that cannot be used (0-based, in the order given), so that the
/// caller can name the line of the file it came from.
class ProfilePointError : public ShallowError {
 public:
  ProfilePointError(const std::string& what, std::size_t point) : ShallowError(what), point_(point) {}
  std::size_t point() const { return point_; }

 private:
  std::size_t point_;
};

}  // namespace granflow::shallow
