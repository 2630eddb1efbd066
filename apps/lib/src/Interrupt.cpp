#include "granflow/app/Interrupt.hpp"

#include <csignal>
#include <cstring>
#include <ctime>
#include <memory>

namespace granflow::app {
namespace {

volatile std::sig_atomic_t g_signal = 0;
// When the first signal came (CLOCK_MONOTONIC, whole seconds and nanoseconds).
volatile std::sig_atomic_t g_firstSeconds = 0;
volatile std::sig_atomic_t g_firstNanoseconds = 0;

// A repeat this soon after the first signal is the same request delivered twice, not a user
// asking again: `timeout` and batch systems signal the process and then its whole process
// group, and when the handler has run between the two deliveries the second would otherwise
// kill the run before it stops cleanly.
constexpr double kRepeatWindowSeconds = 1.0;

double sinceFirst(const timespec& now) {
  return static_cast<double>(now.tv_sec - g_firstSeconds) + 1e-9 * static_cast<double>(now.tv_nsec - g_firstNanoseconds);
}

extern "C" void onSignal(int signal) {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe
  if (g_signal == signal) {
    if (sinceFirst(now) < kRepeatWindowSeconds) return;
    // Asked again: stop now.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_firstSeconds = static_cast<std::sig_atomic_t>(now.tv_sec);
  g_firstNanoseconds = static_cast<std::sig_atomic_t>(now.tv_nsec);
  g_signal = signal;
}

}  // namespace

void installInterruptHandlers() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // reads and writes in progress carry on
  for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaction(s, &action, nullptr);
}

int interruptSignal() { return static_cast<int>(g_signal); }
void requestInterrupt(int signal) { g_signal = signal; }

std::string signalName(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGUSR1: return "SIGUSR1";
    default: return "signal " + std::to_string(signal);
  }
}

void throwIfInterrupted(const std::string& kept) {
  if (const int s = interruptSignal()) throw Interrupted("interrupted by " + signalName(s) + ": " + kept);
}

bool checkpointWanted(bool intervalDue, long checkpointEvery) { return intervalDue || (interruptSignal() && checkpointEvery > 0); }

void stopIfInterrupted(double tau, const std::filesystem::path& written) {
  if (!interruptSignal()) return;
  if (written.empty())
    throwIfInterrupted("checkpoints are off ([chute] checkpoint_interval_tau = 0), so there is nothing to resume from; no output was written");
  throwIfInterrupted("stopped at t = " + std::to_string(tau) + " tau with a checkpoint, " + written.string() +
                     "; no output was written. Continue with the same command and --resume");
}

dem::ProgressHook interruptible(dem::ProgressHook display) {
  auto seen = std::make_shared<int>(0);
  return [display = std::move(display), seen](const dem::PhaseReport& r) {
    if (display) display(r);
    if (interruptSignal() && ++*seen >= 2)
      throw Interrupted("interrupted by " + signalName(interruptSignal()) + " in the " + r.phase + " at t = " + std::to_string(r.t) +
                        " tau, before its first checkpoint: nothing to resume from (run the command again)");
  };
}

}  // namespace granflow::app
