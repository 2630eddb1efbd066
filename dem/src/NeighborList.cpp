#include "granflow/dem/NeighborList.hpp"

#include <algorithm>
#include <cmath>

namespace granflow::dem {

NeighborList::NeighborList(const Box& box, double skin) : box_(box), skin_(skin) {}

bool NeighborList::update(const Particles& p) {
  if (!needsBuild(p, 0, p.size())) return false;
  build(p);
  return true;
}

bool NeighborList::needsBuild(const Particles& p, std::size_t begin, std::size_t end) const {
  if (x0_.size() != p.size()) return true;
  const double limit = 0.25 * skin_ * skin_;
  for (std::size_t i = begin; i < end; ++i) {
    const double dx = Box::wrap(p.x[i] - x0_[i], box_.Lx), dy = Box::wrap(p.y[i] - y0_[i], box_.Ly),
                 dz = Box::wrap(p.z[i] - z0_[i], box_.Lz);
    if (dx * dx + dy * dy + dz * dz > limit) return true;
  }
  return false;
}

void NeighborList::build(const Particles& p) {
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
  const double L[3] = {box_.Lx, box_.Ly, box_.Lz};
  int nc[3];
  double origin[3], size[3];
  for (int k = 0; k < 3; ++k) {
    if (L[k] > 0.0) {
      origin[k] = 0.0;
      nc[k] = std::max(1, static_cast<int>(std::floor(L[k] / cut)));
      size[k] = L[k] / nc[k];
    } else {
      origin[k] = lo[k] - 1e-9;
      const double extent = std::max(hi[k] - lo[k] + 2e-9, cut);
      nc[k] = std::max(1, static_cast<int>(std::floor(extent / cut)));
      size[k] = extent / nc[k];
    }
  }
  auto cellOf = [&](std::size_t i, int* c) {
    const double pos[3] = {p.x[i], p.y[i], p.z[i]};
    for (int k = 0; k < 3; ++k) {
      double u = pos[k] - origin[k];
      if (L[k] > 0.0) u -= L[k] * std::floor(u / L[k]);
      c[k] = std::clamp(static_cast<int>(u / size[k]), 0, nc[k] - 1);
    }
  };
  // Counting sort into cells, with the candidates' positions, radii and pairing flags copied
  // in cell order: each neighbour cell is then one contiguous run of memory.
  const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
  std::vector<int> cells(3 * n);
  std::vector<std::uint32_t> cellId(n), start(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cellOf(i, &cells[3 * i]);
    cellId[i] = static_cast<std::uint32_t>((static_cast<std::size_t>(cells[3 * i + 2]) * nc[1] + cells[3 * i + 1]) * nc[0] + cells[3 * i]);
    ++start[cellId[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
  struct Candidate {
    double x, y, z, r;
    std::uint32_t index;
    std::int32_t body;  ///< -1: pairs with everything; else not with its own body
    bool fixed;
  };
  std::vector<Candidate> sorted(n);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      sorted[fill[cellId[i]]++] = {p.x[i], p.y[i], p.z[i], p.radius[i], static_cast<std::uint32_t>(i),
                                   p.body.empty() ? -1 : p.body[i], p.fixed(i)};
  }
  std::vector<Pair> fresh;
  fresh.reserve(pairs_.size() + pairs_.size() / 8);
  std::vector<std::uint32_t> mine;
  for (std::size_t i = 0; i < n; ++i) {
    mine.clear();
    const int* c = &cells[3 * i];
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
    const bool fixedI = p.fixed(i);
    const std::int32_t bodyI = p.body.empty() ? -1 : p.body[i];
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
          for (std::uint32_t k = start[id]; k < start[id + 1]; ++k) {
            const Candidate& q = sorted[k];
            if (q.index <= i) continue;
            if ((fixedI && q.fixed) || (bodyI >= 0 && q.body == bodyI)) continue;
            const double ddx = Box::wrap(q.x - xi, L[0]), ddy = Box::wrap(q.y - yi, L[1]), ddz = Box::wrap(q.z - zi, L[2]);
            const double rc = ri + q.r + skin_;  // as bruteForcePairs adds them
            if (ddx * ddx + ddy * ddy + ddz * ddz < rc * rc) mine.push_back(q.index);
          }
        }
    // Small periodic boxes can reach the same neighbour through two images: keep one.
    std::sort(mine.begin(), mine.end());
    mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
    for (auto j : mine) {
      Pair pr{static_cast<std::uint32_t>(i), j};
      pr.mEff = 1.0 / (p.invMass[i] + p.invMass[j]);
      pr.sqrtMEff = std::sqrt(pr.mEff);
      fresh.push_back(pr);
    }
  }
  // Carry the tangential history over from the previous list (both sorted by (i, j)).
  std::size_t k = 0;
  for (auto& pr : fresh) {
    while (k < pairs_.size() && (pairs_[k].i < pr.i || (pairs_[k].i == pr.i && pairs_[k].j < pr.j))) ++k;
    if (k < pairs_.size() && pairs_[k].i == pr.i && pairs_[k].j == pr.j) {
      pr.xi = pairs_[k].xi;
      pr.touching = pairs_[k].touching;
    }
  }
  pairs_ = std::move(fresh);
  x0_ = p.x;
  y0_ = p.y;
  z0_ = p.z;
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

void NeighborList::restore(std::vector<Pair> pairs, std::vector<double> x0, std::vector<double> y0, std::vector<double> z0,
                           long rebuilds) {
  pairs_ = std::move(pairs);
  x0_ = std::move(x0);
  y0_ = std::move(y0);
  z0_ = std::move(z0);
  indexBySphere(x0_.size());
  rebuilds_ = rebuilds;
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
