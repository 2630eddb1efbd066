// The owner-computes partition's balance by measured time (dem/include/granflow/dem/PartBalance.hpp).
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "granflow/dem/PartBalance.hpp"

using granflow::dem::PartBalance;

namespace {
// One generation of the list: part t's thread is busy share_t * cost_t ticks (cost_t: its core's
// ticks per unit of work, larger on a slower core or with more crossing pairs).
void measure(PartBalance& b, const std::vector<double>& cost) {
  for (int t = 0; t < b.parts(); ++t) b.add(t, static_cast<std::uint64_t>(1e9 * b.share(t) * cost[static_cast<std::size_t>(t)]));
}
}  // namespace

TEST_CASE("The partition's shares converge to equal times on cores of different speed", "[dem][threads][balance]") {
  PartBalance b;
  b.reset(2);
  CHECK(b.share(0) == 0.5);
  CHECK(b.before(1) == 0.5);
  b.update();  // nothing measured: the shares stay
  CHECK(b.share(0) == 0.5);
  // Part 0 costs 1.5 times as much per unit (its crossing pairs, a slower core): equal times need
  // shares 1/1.5 : 1, i.e. 0.4 : 0.6. One update goes halfway from 0.5 towards the 0.4 that the
  // first measurement predicts.
  const std::vector<double> cost{1.5, 1.0};
  measure(b, cost);
  b.update();
  CHECK(b.share(0) == Approx(0.45).epsilon(1e-9));
  CHECK(b.share(0) + b.share(1) == Approx(1.0).epsilon(1e-12));
  for (int k = 0; k < 40; ++k) {
    measure(b, cost);
    b.update();
  }
  CHECK(b.share(0) == Approx(0.4).epsilon(1e-6));
  CHECK(b.before(1) == Approx(0.4).epsilon(1e-6));
  CHECK(b.share(0) * cost[0] == Approx(b.share(1) * cost[1]).epsilon(1e-6));  // equal times
}

TEST_CASE("A part's share stays within a quarter and four times of equal", "[dem][threads][balance]") {
  PartBalance b;
  b.reset(4);
  const std::vector<double> cost{100.0, 1.0, 1.0, 1.0};  // a core that all but stopped
  for (int k = 0; k < 60; ++k) {
    measure(b, cost);
    b.update();
  }
  // The clamp holds part 0 at a quarter of equal (1/16) before the renormalisation; the others share the rest equally.
  CHECK(b.share(0) < 0.25 / 4 * 1.01);
  CHECK(b.share(0) > 0.25 / 4 * 0.9);
  CHECK(b.share(1) == Approx(b.share(3)).epsilon(1e-9));
  CHECK(b.before(4) == Approx(1.0).epsilon(1e-12));
  b.reset(3);  // a new part count starts equal
  CHECK(b.share(2) == Approx(1.0 / 3.0).epsilon(1e-15));
}
