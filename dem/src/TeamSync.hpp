#pragma once
// The waits inside a team's step, without system calls. libgomp's barrier ends with a futex
// wake, a system call on every barrier; on this project's 2-vCPU VM that is 1.3 us a barrier
// (a spinning barrier of the same two threads: 0.09 us; a cache line's round trip between the
// cores 0.1-0.4 us), against ~35 us of work per thread in a step of the AR 1 chute. Internal
// to dem/.
//
// A wait spins for ~0.1 ms, then blocks (C++20 atomic wait: a futex on Linux, woken by the
// notify, which costs no system call while nobody blocks): a team larger than the cores it runs
// on, or sharing them with other runs, gives the cores up instead of burning them.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#include <x86intrin.h>
#endif

namespace granflow::dem {

/// The spins before a wait blocks: ~0.1 ms when every thread of the team has a core of its own,
/// a few when the team outnumbers the cores (a spinning thread would hold the core its awaited
/// team mate needs).
inline int spinBudget(int team, int cores) { return team <= cores ? 4096 : 16; }

/// Returns once `a` holds `want` (values only move forwards to it), blocking after `spins` spins.
inline void awaitValue(const std::atomic<std::uint32_t>& a, std::uint32_t want, int spins) {
  for (int k = 0; k < spins; ++k) {
    if (a.load(std::memory_order_acquire) == want) return;
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
  }
  for (std::uint32_t v = a.load(std::memory_order_acquire); v != want; v = a.load(std::memory_order_acquire))
    a.wait(v, std::memory_order_acquire);
}

/// A barrier for a fixed team: the last thread to arrive starts the next generation.
class SpinBarrier {
 public:
  SpinBarrier(int team, int spins) : team_(static_cast<std::uint32_t>(team)), spins_(spins) {}
  /// The team that meets here, when the runtime gave a region fewer threads than it asked for
  /// (call from one thread, before any waits).
  void setTeam(int team) { team_ = static_cast<std::uint32_t>(team); }
  void wait() {
    const std::uint32_t gen = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == team_) {
      arrived_.store(0, std::memory_order_relaxed);  // before the release below: seen by the next generation's arrivals
      generation_.store(gen + 1, std::memory_order_release);
      generation_.notify_all();
    } else {
      awaitValue(generation_, gen + 1, spins_);
    }
  }

 private:
  alignas(64) std::atomic<std::uint32_t> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
  std::uint32_t team_;
  int spins_;
};

/// One flag per owner-computes part, each on a cache line of its own: the part's thread opens
/// it in a round once the part's crossing pairs are in their slots, and a later part's thread
/// waits for the flags of the parts before its own instead of the whole team meeting: the
/// first part, which needs no other part's slots, goes on to its own pairs at once.
class PartGate {
 public:
  /// Flags for `parts` parts, none open (call outside the team).
  void resize(int parts) {
    if (parts == parts_) return;
    flags_ = std::make_unique<Flag[]>(static_cast<std::size_t>(parts));
    parts_ = parts;
  }
  /// A round number no flag holds yet, and `count` rounds after it (call outside the team): a
  /// region's steps use it + 0, 1, ... Near the end of the 32 bits every flag starts again at 0.
  std::uint32_t freshRounds(std::uint32_t count) {
    if (round_ >= 0xFFFFFFFFu - count) {
      for (int t = 0; t < parts_; ++t) flags_[static_cast<std::size_t>(t)].round.store(0, std::memory_order_relaxed);
      round_ = 0;
    }
    return round_ + 1;
  }
  /// Rounds up to `last` are used (call outside the team).
  void used(std::uint32_t last) { round_ = last; }
  /// Part `part`'s slots are written in round `round` (release: a waiter sees the writes before it).
  void open(int part, std::uint32_t round) {
    auto& f = flags_[static_cast<std::size_t>(part)].round;
    f.store(round, std::memory_order_release);
    f.notify_all();
  }
  /// Waits until every part before `part` opened its flag in round `round`.
  void waitBefore(int part, std::uint32_t round, int spins) const {
    for (int u = 0; u < part; ++u) awaitValue(flags_[static_cast<std::size_t>(u)].round, round, spins);
  }

 private:
  struct alignas(64) Flag {
    std::atomic<std::uint32_t> round{0};
  };
  std::unique_ptr<Flag[]> flags_;
  int parts_ = 0;
  std::uint32_t round_ = 0;
};

/// Per-thread values of a step (largest overlap, contacts begun, a failed check), each thread's
/// on a line of its own, combined by every thread after a barrier in thread order: every
/// thread gets the same totals, in the same order whatever the timing.
class StepTotals {
 public:
  explicit StepTotals(int team) : slots_(std::make_unique<Slot[]>(static_cast<std::size_t>(team))), team_(team) {}
  void put(int me, double overlap, long started, bool bad) { slots_[static_cast<std::size_t>(me)] = {overlap, started, bad}; }
  void sum(double& overlap, long& started, bool& bad) const {
    overlap = 0.0;
    started = 0;
    bad = false;
    for (int t = 0; t < team_; ++t) {
      const Slot& s = slots_[static_cast<std::size_t>(t)];
      overlap = overlap > s.overlap ? overlap : s.overlap;
      started += s.started;
      bad = bad || s.bad;
    }
  }

 private:
  struct alignas(64) Slot {
    double overlap = 0.0;
    long started = 0;
    bool bad = false;
  };
  std::unique_ptr<Slot[]> slots_;
  int team_;
};

/// A cheap monotonic count for timing a thread's own work (the time-stamp counter where there
/// is one).
inline std::uint64_t cycleStamp() {
#if defined(__x86_64__) || defined(__i386__)
  return __rdtsc();
#else
  return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

}  // namespace granflow::dem
