#pragma once
// The owner-computes partition's shares of the work, corrected from the parts' measured times.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

namespace granflow::dem {

/// The owner-computes partition's share of the cost per part, corrected from the times the
/// parts' threads measured (LAMMPS's `fix balance ... weight time` does the same for its
/// domains). The cost model (pairs, contacts, spheres) leaves out the crossing pairs' pass,
/// which only the parts below a boundary do, and a core that runs slower than its neighbour
/// (a shared physical core, on a VM); the measured times include both. The partition never
/// changes a result, only who computes it, so this leaves the bits alone.
class PartBalance {
 public:
  /// Equal shares for `parts` parts, no times (when the part count changes).
  void reset(int parts) {
    share_.assign(static_cast<std::size_t>(parts), 1.0 / parts);
    time_ = std::make_unique<Time[]>(static_cast<std::size_t>(parts));
  }
  int parts() const { return static_cast<int>(share_.size()); }
  double share(int t) const { return share_[static_cast<std::size_t>(t)]; }
  /// The fraction of the cost before part t's first sphere.
  double before(int t) const {
    double a = 0.0;
    for (int u = 0; u < t; ++u) a += share_[static_cast<std::size_t>(u)];
    return a;
  }
  /// Part t's thread adds its busy time (waits excluded); only that thread writes it.
  void add(int t, std::uint64_t ticks) { time_[static_cast<std::size_t>(t)].ticks += ticks; }
  /// Moves the shares halfway towards equal times, assuming a part's time is proportional to
  /// its share (call where no thread adds); a part's share stays within [1/4, 4] of equal.
  void update() {
    const std::size_t n = share_.size();
    double total = 0.0;
    std::vector<double> speed(n);
    for (std::size_t t = 0; t < n; ++t) {
      if (time_[t].ticks == 0) return;  // not measured (yet): keep the shares
      speed[t] = share_[t] / static_cast<double>(time_[t].ticks);
      total += speed[t];
    }
    double sum = 0.0;
    const double equal = 1.0 / static_cast<double>(n);
    for (std::size_t t = 0; t < n; ++t) {
      share_[t] = std::clamp(0.5 * share_[t] + 0.5 * speed[t] / total, 0.25 * equal, 4.0 * equal);
      sum += share_[t];
      time_[t].ticks = 0;
    }
    for (double& a : share_) a /= sum;
  }

 private:
  struct alignas(64) Time {
    std::uint64_t ticks = 0;
  };
  std::vector<double> share_;
  std::unique_ptr<Time[]> time_;
};

}  // namespace granflow::dem
