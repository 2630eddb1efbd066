#include "granflow/app/CommandLog.hpp"

#include <atomic>
#include <exception>
#include <iterator>
#include <mutex>
#include <streambuf>

#include "granflow/app/InputError.hpp"
#include "granflow/app/Progress.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Version.hpp"

namespace granflow::app {
namespace {

std::atomic<std::ostream*> g_progressLog{nullptr};
std::mutex g_logMutex;  // the report and the progress lines share the file

}  // namespace

bool progressLogOpen() { return g_progressLog.load() != nullptr; }

bool writeProgressLog(const std::string& line) {
  std::ostream* log = g_progressLog.load();
  if (!log) return false;
  std::lock_guard<std::mutex> lock(g_logMutex);
  *log << line << std::flush;
  return true;
}

// Writes to the terminal's buffer and to the log's (or, before it opens, to `early`).
class CommandLog::Tee : public std::streambuf {
 public:
  Tee(std::streambuf* terminal, CommandLog& log) : terminal_(terminal), log_(log) {}

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    const char ch = static_cast<char>(c);
    return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    terminal_->sputn(s, n);
    std::lock_guard<std::mutex> lock(g_logMutex);
    if (log_.file_.is_open()) log_.file_.write(s, n);
    else log_.early_.write(s, n);
    return n;
  }
  int sync() override {
    terminal_->pubsync();
    std::lock_guard<std::mutex> lock(g_logMutex);
    if (log_.file_.is_open()) log_.file_.flush();
    return 0;
  }

 private:
  std::streambuf* terminal_;
  CommandLog& log_;
};

CommandLog::CommandLog(std::ostream& terminalOut, std::ostream& terminalErr)
    : outBuf_(std::make_unique<Tee>(terminalOut.rdbuf(), *this)),
      errBuf_(std::make_unique<Tee>(terminalErr.rdbuf(), *this)),
      out_(outBuf_.get()),
      err_(errBuf_.get()) {}

CommandLog::~CommandLog() {
  if (g_progressLog.load() == &file_) g_progressLog.store(nullptr);
  out_.flush();
  err_.flush();
  if (!file_.is_open()) return;
  file_.close();
  // Failing (an exception on its way to main): a log that is all the run would leave is removed.
  if (std::uncaught_exceptions() > 0 && createdLog_) {
    std::error_code ec;
    const bool alone = std::distance(std::filesystem::directory_iterator(dir_, ec), std::filesystem::directory_iterator()) == 1;
    if (!ec && alone) {
      std::filesystem::remove(dir_ / "log.txt", ec);
      if (createdDir_) std::filesystem::remove(dir_, ec);
    }
  }
}

void CommandLog::open(const std::filesystem::path& dir, const std::string& command, const std::string& resolvedScene, bool progress) {
  if (file_.is_open()) return;
  std::error_code ec;
  dir_ = dir;
  createdDir_ = !std::filesystem::exists(dir);
  createdLog_ = !std::filesystem::exists(dir / "log.txt");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the output directory (" + ec.message() + ")");
  std::lock_guard<std::mutex> lock(g_logMutex);
  file_.open(dir / "log.txt", std::ios::app);
  if (!file_) throw InputError((dir / "log.txt").string() + ": cannot write the log");
  file_ << "== " << utcTimestamp() << " granflow " << codeVersion() << ": " << command << "\n"
        << "-- resolved scene --\n" << resolvedScene << "-- report --\n" << early_.str() << std::flush;
  early_.str("");
  if (progress) g_progressLog.store(&file_);
}

RunIo CommandLog::runIo(const std::string& command, const std::string& resolvedScene) {
  return RunIo{out_, err_, phaseProgress(""), command,
               [this, command, resolvedScene](const std::string& dir) { open(dir, command, resolvedScene); }};
}

}  // namespace granflow::app
