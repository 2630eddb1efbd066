#pragma once
// Errors in what the user gave us (scene files, tables, command-line values). The app prints
// the message and exits with status 2; nothing is written.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace granflow::app {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// Text from a file as a message may quote it: control bytes (a NUL would end the message) as \xNN.
inline std::string printable(std::string_view text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x20 || b == 0x7f) {
      out += "\\x";
      out += hex[b >> 4];
      out += hex[b & 15];
    } else {
      out += c;
    }
  }
  return out;
}

/// Every file granflow reads (scenes, tables, profiles, calibrations, checkpoints) is a regular
/// file: a FIFO or a device would block the read, a directory cannot be parsed.
inline void requireRegularFile(const std::filesystem::path& file, const std::string& what) {
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(st)) throw InputError(file.string() + ": no such " + what);
  if (!std::filesystem::is_regular_file(st))
    throw InputError(file.string() + ": not a regular file (" +
                     (std::filesystem::is_directory(st) ? std::string("a directory") : std::string("a FIFO, socket or device")) +
                     "); a " + what + " must be a regular file");
}

/// Exit status for bad input and failed runs.
inline constexpr int kExitInputError = 2;

}  // namespace granflow::app
