#pragma once
// Output that is never half-written: every file of a run is first written under a temporary
// name in its directory and renamed into place by commit(). A run that fails before commit()
// leaves nothing behind (the destructor removes the temporaries) and never touches older
// results.
#include <filesystem>
#include <string>
#include <vector>

namespace granflow::app {

class OutputStage {
 public:
  /// Creates `dir` (and parents) if needed. Throws InputError if it cannot.
  explicit OutputStage(std::filesystem::path dir);
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;

  /// A temporary path for the file that will become dir/name at commit().
  std::filesystem::path stage(const std::string& name);
  void writeText(const std::string& name, const std::string& content);
  /// Renames every staged file into place. Returns the final paths.
  std::vector<std::filesystem::path> commit();
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path finalPath(const std::string& name) const { return dir_ / name; }

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // temp, final
  bool committed_ = false;
};

/// Writes one file atomically (temporary name + rename).
void writeFileAtomic(const std::filesystem::path& file, const std::string& content);

/// Removes from `dir` the temporaries (".<name>.tmp.<pid>") that a process killed between the
/// write and the rename of an OutputStage or writeFileAtomic left behind: never a result.
void removeStaleTemporaries(const std::filesystem::path& dir);

}  // namespace granflow::app
