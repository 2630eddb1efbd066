#include "granflow/app/Progress.hpp"

#include <unistd.h>

namespace granflow::app {

Progress::Progress(std::string label, double total, std::string unit, std::FILE* stream)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), stream_(stream),
      interactive_(::isatty(::fileno(stream)) == 1),
      start_(std::chrono::steady_clock::now()), last_(start_ - std::chrono::seconds(1)) {}

void Progress::update(double done, const std::string& extra) {
  if (!interactive_) return;
  const auto now = std::chrono::steady_clock::now();
  // The rate counts from the first report: a resumed run starts part way through.
  if (!first_) {
    first_ = done;
    start_ = now;
  }
  if (now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? (done - *first_) / elapsed : 0.0;
  const double percent = total_ > 0.0 ? 100.0 * done / total_ : 0.0;
  if (rate > 0.0)
    std::fprintf(stream_, "\r%s %5.1f%%  %.3g %s/s  ETA %.0f s  %s\033[K", label_.c_str(), percent, rate, unit_.c_str(),
                 (total_ - done) / rate, extra.c_str());
  else
    std::fprintf(stream_, "\r%s %5.1f%%  %s\033[K", label_.c_str(), percent, extra.c_str());
  std::fflush(stream_);
}

void Progress::finish() {
  if (!interactive_) return;
  std::fprintf(stream_, "\r\033[K");
  std::fflush(stream_);
}

std::function<void(const std::string&, double, double)> phaseProgress(std::string prefix) {
  struct State {
    std::string prefix, phase;
    std::unique_ptr<Progress> line;
    double last = -1.0;
    ~State() {
      if (line) line->finish();
    }
  };
  auto st = std::make_shared<State>();
  st->prefix = std::move(prefix);
  return [st](const std::string& phase, double t, double tEnd) {
    if (!st->line || phase != st->phase || t < st->last) {
      if (st->line) st->line->finish();
      st->phase = phase;
      st->line = std::make_unique<Progress>(st->prefix + phase, tEnd, "tau");
    }
    st->last = t;
    st->line->update(t);
  };
}

}  // namespace granflow::app
