#include "granflow/app/OutputStage.hpp"

#include <fstream>
#include <system_error>
#include <unistd.h>

#include "granflow/app/InputError.hpp"

namespace granflow::app {

namespace {
constexpr const char* kTempInfix = ".tmp.";
// An output being replaced, set aside until the new ones are all in place (never cleaned up as
// stale: after a crash mid-commit it is the old result).
constexpr const char* kOldInfix = ".old.";

std::filesystem::path tempName(const std::filesystem::path& final) {
  // Built by append: GCC 12 warns falsely (-Wrestrict) on "." + std::string temporaries.
  std::string name(".");
  name.append(final.filename().string()).append(kTempInfix).append(std::to_string(::getpid()));
  return final.parent_path() / name;
}

void writeAll(const std::filesystem::path& p, const std::string& content) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << content;
  out.close();
  if (!out) throw InputError(p.string() + ": cannot write");
}
}  // namespace

OutputStage::OutputStage(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw InputError(dir_.string() + ": cannot create output directory (" + ec.message() + ")");
}

OutputStage::~OutputStage() {
  if (committed_) return;
  for (const auto& [tmp, final] : staged_) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
  }
}

std::filesystem::path OutputStage::stage(const std::string& name) {
  const auto final = dir_ / name;
  const auto tmp = tempName(final);
  staged_.emplace_back(tmp, final);
  return tmp;
}

void OutputStage::writeText(const std::string& name, const std::string& content) {
  writeAll(stage(name), content);
}

std::vector<std::filesystem::path> OutputStage::commit() {
  namespace fs = std::filesystem;
  // All of a run's outputs or none: a directory where an output goes is found before anything
  // moves; the files being replaced are set aside first and put back if a rename fails.
  for (const auto& [tmp, final] : staged_) {
    std::error_code ec;
    if (fs::is_directory(fs::symlink_status(final, ec)))
      throw InputError(final.string() + ": cannot write this output, a directory is in its place (nothing was replaced)");
  }
  std::vector<std::pair<fs::path, fs::path>> setAside;  // (final, its old file)
  std::vector<fs::path> placed;
  auto undo = [&] {
    std::error_code ec;
    for (const auto& f : placed) fs::remove(f, ec);
    for (const auto& [final, old] : setAside) fs::rename(old, final, ec);
  };
  for (const auto& [tmp, final] : staged_) {
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(final, ec))) continue;
    fs::path old = final.parent_path() / ("." + final.filename().string() + kOldInfix + std::to_string(::getpid()));
    fs::rename(final, old, ec);
    if (ec) {
      undo();
      throw InputError(final.string() + ": cannot replace it (" + ec.message() + "); nothing was replaced");
    }
    setAside.emplace_back(final, old);
  }
  std::vector<fs::path> out;
  for (const auto& [tmp, final] : staged_) {
    std::error_code ec;
    fs::rename(tmp, final, ec);
    if (ec) {
      undo();
      throw InputError(final.string() + ": cannot rename into place (" + ec.message() + "); nothing was replaced");
    }
    placed.push_back(final);
    out.push_back(final);
  }
  for (const auto& [final, old] : setAside) {
    std::error_code ec;
    fs::remove(old, ec);
  }
  committed_ = true;
  return out;
}

void writeFileAtomic(const std::filesystem::path& file, const std::string& content) {
  const auto tmp = tempName(file);
  writeAll(tmp, content);
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(file.string() + ": cannot rename into place");
  }
}

void removeStaleTemporaries(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() > 1 && name[0] == '.' && name.find(kTempInfix) != std::string::npos)
      std::filesystem::remove(e.path(), ec);
  }
}

}  // namespace granflow::app
