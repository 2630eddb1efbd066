#pragma once
// Helpers shared by the Catch2 tests: seeded noise and coverage counting.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <sys/wait.h>

#include "granflow/dem/Chute.hpp"
#include "granflow/dem/DemEngine.hpp"
#include "granflow/flowrule/Statistics.hpp"

namespace granflow::test {

/// Soft contacts (k_n = k_t = 2e4 m g/d, dt = 3.8e-4 tau: the smoke preset's) on chute c's box at
/// slope theta, a particle below the base counted lost: small DEM chutes that run in seconds.
inline dem::DemSettings softChuteSettings(const dem::Chute& c, double thetaDeg = 0.0) {
  dem::DemSettings ds;
  ds.box = c.box;
  ds.contact.kn = ds.contact.kt = 2e4;
  ds.dt = 3.8e-4;
  ds.lossBelowZ = -1.6;
  ds.gravity = dem::tiltedGravity(thetaDeg);
  return ds;
}

/// Is |estimate - truth| within the Student-t interval equivalent to +-2 sigma?
inline bool withinTwoSigma(double estimate, double stdError, double truth, double dof) {
  return std::fabs(estimate - truth) <= flowrule::studentTSigmaMultiplier(2.0, dof) * stdError;
}

}  // namespace granflow::test

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace granflow::test {

/// A fresh temporary directory, removed with its contents at scope exit.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "granflow-test-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  std::filesystem::path write(const std::string& name, const std::string& content) const {
    std::ofstream(path_ / name) << content;
    return path_ / name;
  }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int status = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs the granflow binary built with this test suite; `args` is shell-quoted by the caller.
inline CommandResult runGranflow(const std::string& args, const std::string& prefix = "") {
  const TempDir tmp;
  const std::string cmd = prefix + std::string(GRANFLOW_BINARY) + " " + args + " > " +
                          (tmp / "out.txt").string() + " 2>&1";
  const int raw = std::system(cmd.c_str());
  CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(tmp / "out.txt");
  r.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

/// The same, killed with SIGKILL after `seconds` if still running (coreutils timeout); the
/// status is then not 0.
inline CommandResult runGranflowKilledAfter(const std::string& args, double seconds) {
  return runGranflow(args, "timeout -s KILL " + std::to_string(seconds) + " ");
}

/// A file's whole content (empty if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The data rows of a text output (its '#' comment lines, which carry the run record, dropped).
inline std::string dataRows(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line, out;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') out += line + "\n";
  return out;
}

inline bool isEmptyDir(const std::filesystem::path& p) {
  return !std::filesystem::exists(p) || std::filesystem::is_empty(p);
}

}  // namespace granflow::test
