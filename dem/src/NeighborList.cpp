#include "granflow/dem/NeighborList.hpp"

#include "granflow/dem/SpatialOrder.hpp"

#include "ListDisplacement.hpp"

#include <algorithm>
#include <cmath>

namespace granflow::dem {

NeighborList::NeighborList(const Box& box, double skin) : box_(box), skin_(skin) {}

bool NeighborList::needsBuild(const Particles& p, std::size_t begin, std::size_t end, double elapsed) const {
  if (x0_.size() != p.size()) return true;
  return mayHaveClosed(p, x0_.data(), y0_.data(), z0_.data(), begin, end, elapsed, skin_);
}

ListDisplacementTest NeighborList::displacementTest(const Particles& p, const double* x0, const double* y0, const double* z0,
                                                   double elapsed, double skin) const {
  return {p.x.data(), p.y.data(), p.z.data(), x0, y0, z0, p.invMass.data(), box_.Lx, box_.Ly, box_.Lz,
          frame_[0] * elapsed, frame_[1] * elapsed, frame_[2] * elapsed, frame_[3] * elapsed,
          rMaxMoving_, bandLo_, bandHi_, skin};
}

bool NeighborList::mayHaveClosed(const Particles& p, const double* x0, const double* y0, const double* z0, std::size_t begin,
                                 std::size_t end, double elapsed, double skin) const {
  return listMayMissPairs(displacementTest(p, x0, y0, z0, elapsed, skin), begin, end);
}

bool NeighborList::needsBuild(const Particles& p, std::size_t begin, std::size_t end, double elapsed, const Reference& other,
                              bool& closed) const {
  if (x0_.size() != p.size()) return closed = true;
  const DisplacementVerdicts v =
      twoReferencesMayMiss(displacementTest(p, x0_.data(), y0_.data(), z0_.data(), elapsed, skin_),
                           displacementTest(p, other.x0, other.y0, other.z0, other.elapsed, other.skin), begin, end);
  closed = v.second;
  return v.first;
}

void NeighborList::findReach(const Particles& p) {
  // A moving sphere touches a fixed one only within r_i + r_k < 2 r_max of its height.
  double rmax = 0.0, lo = 1e300, hi = -1e300;
  rMaxMoving_ = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    rmax = std::max(rmax, p.radius[i]);
    if (!p.fixed(i)) {
      rMaxMoving_ = std::max(rMaxMoving_, p.radius[i]);
      continue;
    }
    lo = std::min(lo, p.z[i]);
    hi = std::max(hi, p.z[i]);
  }
  bandLo_ = lo - 2.0 * rmax;
  bandHi_ = hi + 2.0 * rmax;
}

void NeighborList::buildInTeam(const Particles& p, int me, int team) {
#pragma omp single
  sortIntoCells(p, team);
  const std::size_t t = static_cast<std::size_t>(me);
  searchRange(p, split_[t], split_[t + 1], ranges_[t]);
#pragma omp barrier
#pragma omp single
  finishBuild(p, team);
}

void NeighborList::layOutGrid(const Particles& p, CellGrid& g) const {
  const std::size_t n = p.size();
  // Fixed particles (the base) never pair with each other, so cells need only hold the
  // largest moving radius plus the largest radius: 1.45 d instead of 1.7 d over the paper's
  // base (0.63x the candidates).
  double rmax = 0.0, rmaxMoving = 0.0;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p.radius[i]);
    if (!p.fixed(i)) rmaxMoving = std::max(rmaxMoving, p.radius[i]);
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    for (int k = 0; k < 3; ++k) { lo[k] = std::min(lo[k], c[k]); hi[k] = std::max(hi[k], c[k]); }
  }
  const double cut = rmax + (rmaxMoving > 0.0 ? rmaxMoving : rmax) + skin_;
  g.L[0] = box_.Lx; g.L[1] = box_.Ly; g.L[2] = box_.Lz;
  for (int k = 0; k < 3; ++k) {
    if (g.L[k] > 0.0) {
      g.origin[k] = 0.0;
      g.nc[k] = std::max(1, static_cast<int>(std::floor(g.L[k] / cut)));
      g.size[k] = g.L[k] / g.nc[k];
    } else {
      g.origin[k] = lo[k] - 1e-9;
      const double extent = std::max(hi[k] - lo[k] + 2e-9, cut);
      g.nc[k] = std::max(1, static_cast<int>(std::floor(extent / cut)));
      g.size[k] = extent / g.nc[k];
    }
  }
}

std::uint32_t NeighborList::CellGrid::place(double x, double y, double z, int* c) const {
  const double pos[3] = {x, y, z};
  for (int k = 0; k < 3; ++k) {
    double u = pos[k] - origin[k];
    if (L[k] > 0.0) u -= L[k] * std::floor(u / L[k]);
    c[k] = std::clamp(static_cast<int>(u / size[k]), 0, nc[k] - 1);
  }
  return static_cast<std::uint32_t>((static_cast<std::size_t>(c[2]) * nc[1] + c[1]) * nc[0] + c[0]);
}

std::vector<std::uint32_t> NeighborList::buildCellOrder(const Particles& p, std::size_t first) const {
  const std::size_t n = p.size();
  if (first >= n) return identityPermutation(n);
  CellGrid g;
  layOutGrid(p, g);
  std::vector<std::uint32_t> cellOf(n - first);
  for (std::size_t k = first; k < n; ++k) {
    int c[3];
    cellOf[k - first] = g.place(p.x[k], p.y[k], p.z[k], c);
  }
  return orderByKey(cellOf, static_cast<std::size_t>(g.nc[0]) * g.nc[1] * g.nc[2], first);
}

void NeighborList::sortIntoCells(const Particles& p, int team) {
  const std::size_t n = p.size();
  CellGrid& g = grid_;
  layOutGrid(p, g);
  // Counting sort into cells, with the candidates' positions, radii and pairing flags copied
  // in cell order.
  const std::size_t ncell = static_cast<std::size_t>(g.nc[0]) * g.nc[1] * g.nc[2];
  g.cells.resize(3 * n);
  g.cellId.resize(n);
  g.start.assign(ncell + 1, 0);
  // Whether the spheres are in this grid's cell order (buildCellOrder's, after the fixed ones):
  // then a moving sphere's neighbours in a cell before its own all have smaller indices.
  g.inCellOrder = true;
  bool moving = false;
  std::uint32_t last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    g.cellId[i] = g.place(p.x[i], p.y[i], p.z[i], &g.cells[3 * i]);
    ++g.start[g.cellId[i] + 1];
    if (p.fixed(i)) {
      g.inCellOrder = g.inCellOrder && !moving;
    } else {
      g.inCellOrder = g.inCellOrder && (!moving || g.cellId[i] >= last);
      moving = true;
      last = g.cellId[i];
    }
  }
  for (std::size_t c = 0; c < ncell; ++c) g.start[c + 1] += g.start[c];
  g.sorted.resize(n);
  {
    std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      g.sorted[fill[g.cellId[i]]++] = {p.x[i], p.y[i], p.z[i], p.radius[i], static_cast<std::uint32_t>(i),
                                       p.body.empty() ? -1 : p.body[i], p.fixed(i)};
  }
  // The searches' ranges: about equal pairs each by the last list (spheres move little between
  // builds), equal counts for a first build. Any split gives the same list.
  const std::size_t parts = static_cast<std::size_t>(team);
  ranges_.resize(std::max(ranges_.size(), parts));
  split_.assign(parts + 1, n);
  split_[0] = 0;
  const bool indexed = firstAsI_.size() == n + 1 && !pairs_.empty();
  for (std::size_t t = 1; t < parts; ++t) {
    if (indexed) {
      const std::uint32_t target = static_cast<std::uint32_t>(pairs_.size() * t / parts);
      split_[t] = static_cast<std::size_t>(std::lower_bound(firstAsI_.begin(), firstAsI_.end(), target) - firstAsI_.begin());
      split_[t] = std::clamp(split_[t], split_[t - 1], n);
    } else {
      split_[t] = n * t / parts;
    }
  }
}

void NeighborList::searchRange(const Particles& p, std::size_t i0, std::size_t i1, std::vector<Pair>& out) const {
  const CellGrid& g = grid_;
  const int* nc = g.nc;
  const double* L = g.L;
  out.clear();
  std::vector<std::uint32_t> mine;
  std::size_t count = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    count = 0;
    const int* c = &g.cells[3 * i];
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
    const bool fixedI = p.fixed(i);
    const std::int32_t bodyI = p.body.empty() ? -1 : p.body[i];
    // In cell order, the cells before a moving sphere's own hold only smaller indices (a fixed
    // sphere's moving neighbours are all later, wherever they are).
    const bool halfShell = g.inCellOrder && !fixedI;
    const std::uint32_t ownCell = g.cellId[i];
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int cc[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
          bool skip = false;
          for (int k = 0; k < 3; ++k) {
            if (cc[k] < 0 || cc[k] >= nc[k]) {
              if (L[k] > 0.0) cc[k] = (cc[k] + nc[k]) % nc[k];
              else skip = true;
            }
          }
          if (skip) continue;
          const std::size_t id = (static_cast<std::size_t>(cc[2]) * nc[1] + cc[1]) * nc[0] + cc[0];
          if (halfShell && id < ownCell) continue;
          const std::uint32_t k0 = g.start[id], k1 = g.start[id + 1];
          if (mine.size() < count + (k1 - k0)) mine.resize(2 * (count + (k1 - k0)));
          for (std::uint32_t k = k0; k < k1; ++k) {
            const Candidate& q = g.sorted[k];
            if (q.index <= i) continue;
            if ((fixedI && q.fixed) || (bodyI >= 0 && q.body == bodyI)) continue;
            const double ddx = Box::wrap(q.x - xi, L[0]), ddy = Box::wrap(q.y - yi, L[1]), ddz = Box::wrap(q.z - zi, L[2]);
            const double rc = ri + q.r + skin_;  // as bruteForcePairs adds them
            // Appended by a count the test advances: the test is mispredicted as a branch.
            mine[count] = q.index;
            count += static_cast<std::size_t>(ddx * ddx + ddy * ddy + ddz * ddz < rc * rc);
          }
        }
    // Small periodic boxes can reach the same neighbour through two images: keep one.
    std::sort(mine.begin(), mine.begin() + static_cast<long>(count));
    const auto last = std::unique(mine.begin(), mine.begin() + static_cast<long>(count));
    for (auto it = mine.begin(); it != last; ++it) {
      const std::uint32_t j = *it;
      Pair pr{static_cast<std::uint32_t>(i), j};
      pr.mEff = 1.0 / (p.invMass[i] + p.invMass[j]);
      pr.sqrtMEff = std::sqrt(pr.mEff);
      out.push_back(pr);
    }
  }
  // Carry the tangential history over from the previous list (both sorted by (i, j)), from the
  // previous list's first pair of sphere i0.
  std::size_t k = static_cast<std::size_t>(
      std::lower_bound(pairs_.begin(), pairs_.end(), i0, [](const Pair& a, std::size_t i) { return a.i < i; }) - pairs_.begin());
  for (auto& pr : out) {
    while (k < pairs_.size() && (pairs_[k].i < pr.i || (pairs_[k].i == pr.i && pairs_[k].j < pr.j))) ++k;
    if (k < pairs_.size() && pairs_[k].i == pr.i && pairs_[k].j == pr.j) {
      pr.xi = pairs_[k].xi;
      pr.touching = pairs_[k].touching;
    }
  }
}

void NeighborList::finishBuild(const Particles& p, int team) {
  if (team == 1) {
    pairs_.swap(ranges_[0]);  // the old list's storage serves the next build's search
  } else {
    std::size_t total = 0;
    for (int t = 0; t < team; ++t) total += ranges_[static_cast<std::size_t>(t)].size();
    pairs_.clear();
    pairs_.reserve(total);
    for (int t = 0; t < team; ++t) pairs_.insert(pairs_.end(), ranges_[static_cast<std::size_t>(t)].begin(), ranges_[static_cast<std::size_t>(t)].end());
  }
  x0_ = p.x;
  y0_ = p.y;
  z0_ = p.z;
  // The frame: vx = vx0 + shear z by least squares over the moving spheres (the shear of a chute
  // flow), vy and vz their midranges. (A NaN velocity makes the frame NaN, which the test reads as
  // a rebuild at every step; the kick's check stops the run.)
  double n = 0.0, sz = 0.0, szz = 0.0, su = 0.0, szu = 0.0, vlo[2] = {1e300, 1e300}, vhi[2] = {-1e300, -1e300};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed(i)) continue;
    n += 1.0;
    sz += p.z[i];
    su += p.vx[i];
    vlo[0] = std::min(vlo[0], p.vy[i]); vhi[0] = std::max(vhi[0], p.vy[i]);
    vlo[1] = std::min(vlo[1], p.vz[i]); vhi[1] = std::max(vhi[1], p.vz[i]);
  }
  frame_ = {0.0, 0.0, 0.0, 0.0};
  if (n > 0.0) {
    const double zm = sz / n, um = su / n;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.fixed(i)) continue;
      szz += (p.z[i] - zm) * (p.z[i] - zm);
      szu += (p.z[i] - zm) * (p.vx[i] - um);
    }
    const double shear = szz > 0.0 ? szu / szz : 0.0;
    frame_ = {um - shear * zm, shear, 0.5 * (vlo[0] + vhi[0]), 0.5 * (vlo[1] + vhi[1])};
  }
  findReach(p);
  indexBySphere(p.size());
  ++rebuilds_;
}

void NeighborList::indexBySphere(std::size_t n) {
  ++generation_;
  // Counting sorts by i and by j; the second is stable, so each sphere's pairs as j stay in
  // pair order.
  firstAsI_.assign(n + 1, 0);
  firstAsJ_.assign(n + 1, 0);
  for (const Pair& pr : pairs_) {
    ++firstAsI_[pr.i + 1];
    ++firstAsJ_[pr.j + 1];
  }
  for (std::size_t s = 0; s < n; ++s) {
    firstAsI_[s + 1] += firstAsI_[s];
    firstAsJ_[s + 1] += firstAsJ_[s];
  }
  asJ_.resize(pairs_.size());
  std::vector<std::uint32_t> fill(firstAsJ_.begin(), firstAsJ_.end() - 1);
  for (std::size_t k = 0; k < pairs_.size(); ++k) asJ_[fill[pairs_[k].j]++] = static_cast<std::uint32_t>(k);
}

void NeighborList::restore(const Particles& p, std::vector<Pair> pairs, std::vector<double> x0, std::vector<double> y0,
                           std::vector<double> z0, long rebuilds, const std::array<double, 4>& frame) {
  pairs_ = std::move(pairs);
  x0_ = std::move(x0);
  y0_ = std::move(y0);
  z0_ = std::move(z0);
  frame_ = frame;
  findReach(p);
  indexBySphere(x0_.size());
  rebuilds_ = rebuilds;
}

void NeighborList::renumber(const std::vector<std::uint32_t>& order) {
  const std::vector<std::uint32_t> to = inversePermutation(order);
  for (Pair& pr : pairs_) {
    std::uint32_t i = to[pr.i], j = to[pr.j];
    if (i > j) {
      std::swap(i, j);
      pr.xi = {-pr.xi[0], -pr.xi[1], -pr.xi[2]};
    }
    pr.i = i;
    pr.j = j;
  }
  // Back in (i, j) order: a stable counting sort by i (orderByKey), then each sphere's few pairs
  // by j (the keys are unique, so this is the order a comparison sort of (i, j) gives).
  std::vector<std::uint32_t> firstSphere(pairs_.size());
  for (std::size_t k = 0; k < pairs_.size(); ++k) firstSphere[k] = pairs_[k].i;
  reorderArray(pairs_, orderByKey(firstSphere, order.size(), 0));
  for (auto b = pairs_.begin(); b != pairs_.end();) {
    const auto e = std::find_if(b, pairs_.end(), [i = b->i](const Pair& pr) { return pr.i != i; });
    std::sort(b, e, [](const Pair& a, const Pair& c) { return a.j < c.j; });
    b = e;
  }
  if (x0_.size() == order.size()) {
    reorderArray(x0_, order);
    reorderArray(y0_, order);
    reorderArray(z0_, order);
  }
  indexBySphere(x0_.size());
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> bruteForcePairs(const Particles& p, const Box& box, double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if ((p.fixed(i) && p.fixed(j)) || p.sameBody(i, j)) continue;
      const double dx = Box::wrap(p.x[j] - p.x[i], box.Lx), dy = Box::wrap(p.y[j] - p.y[i], box.Ly),
                   dz = Box::wrap(p.z[j] - p.z[i], box.Lz);
      const double rc = p.radius[i] + p.radius[j] + skin;
      if (dx * dx + dy * dy + dz * dz < rc * rc)
        out.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
  return out;
}

}  // namespace granflow::dem
