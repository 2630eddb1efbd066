#include "granflow/app/Progress.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "granflow/app/CommandLog.hpp"
#include "granflow/app/RunRecord.hpp"

namespace granflow::app {
namespace {

std::atomic<double> g_interval{30.0};

std::string duration(double seconds) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(0);
  if (seconds < 120.0) s << seconds << " s";
  else if (seconds < 7200.0) s << seconds / 60.0 << " min";
  else s << std::setprecision(1) << seconds / 3600.0 << " h";
  return s.str();
}

}  // namespace

double progressInterval() { return g_interval.load(); }
void setProgressInterval(double seconds) { g_interval.store(seconds); }
bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, double total, std::string unit, std::ostream& stream, bool interactive)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), stream_(stream), interactive_(interactive),
      start_(std::chrono::steady_clock::now()), last_(interactive ? start_ - std::chrono::seconds(1) : start_), lastLog_(start_) {}

Progress::Progress(std::string label, double total, std::string unit)
    : Progress(std::move(label), total, std::move(unit), std::cerr, stderrIsTerminal()) {}

void Progress::update(double done, const std::string& extra) {
  update(done, [&extra] { return extra; });
}

void Progress::update(double done, const std::function<std::string()>& extraText) {
  const auto now = std::chrono::steady_clock::now();
  // The rate counts from the first report: a resumed run starts part way through.
  if (!first_) {
    first_ = done;
    start_ = now;
  }
  const std::chrono::duration<double> interval(progressInterval());
  const bool logDue = progressLogOpen() && now - lastLog_ >= interval;
  const bool shownDue = now - last_ >= (interactive_ ? std::chrono::duration<double>(0.25) : interval);
  if (!logDue && !shownDue) return;
  const std::string extra = extraText();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? (done - *first_) / elapsed : 0.0;
  const double percent = total_ > 0.0 ? 100.0 * done / total_ : 0.0;
  // A time-stamped line: for a stream that is not a terminal, and for the command's log.txt.
  auto line = [&] {
    std::ostringstream l;
    l << std::setprecision(4) << utcTimestamp() << " " << label_ << ": " << done << " of " << total_ << " " << unit_ << " (" << std::fixed
      << std::setprecision(1) << percent << " %)" << std::defaultfloat << std::setprecision(3);
    if (rate > 0.0) l << ", " << rate << " " << unit_ << "/s, ETA " << duration((total_ - done) / rate);
    if (!extra.empty()) l << "; " << extra;
    l << "\n";
    return l.str();
  };
  if (logDue && writeProgressLog(line())) lastLog_ = now;
  if (!shownDue) return;
  last_ = now;
  if (interactive_) {
    std::ostringstream l;
    l << "\r" << label_ << " " << std::fixed << std::setprecision(1) << std::setw(5) << percent << "%" << std::defaultfloat << std::setprecision(3);
    if (rate > 0.0) l << "  " << rate << " " << unit_ << "/s  ETA " << duration((total_ - done) / rate);
    if (!extra.empty()) l << "  " << extra;
    l << "\033[K";
    stream_ << l.str() << std::flush;
  } else {
    stream_ << line() << std::flush;
  }
}

void Progress::finish() {
  if (interactive_) stream_ << "\r\033[K" << std::flush;
}

dem::ProgressHook phaseProgress(std::string prefix) { return phaseProgress(std::move(prefix), std::cerr, stderrIsTerminal()); }

dem::ProgressHook phaseProgress(std::string prefix, std::ostream& stream, bool interactive) {
  struct State {
    std::string prefix, phase;
    std::ostream* stream = nullptr;
    bool interactive = false;
    std::unique_ptr<Progress> line;
    double last = -1.0;
    ~State() {
      if (line) line->finish();
    }
  };
  auto st = std::make_shared<State>();
  st->prefix = std::move(prefix);
  st->stream = &stream;
  st->interactive = interactive;
  return [st](const dem::PhaseReport& r) {
    if (!st->line || r.phase != st->phase || r.t < st->last) {
      if (st->line) st->line->finish();
      st->phase = r.phase;
      st->line = std::make_unique<Progress>(st->prefix + r.phase, r.tEnd, "tau", *st->stream, st->interactive);
    }
    st->last = r.t;
    st->line->update(r.t, std::function<std::string()>([&r] {
      std::ostringstream extra;
      extra << std::setprecision(4) << "u = " << r.u << " sqrt(gd), h = " << r.h << " d, KE = " << std::setprecision(3) << r.kePerParticle
            << " m g d per particle";
      return extra.str();
    }));
  };
}

}  // namespace granflow::app
