#include "NearPairs.hpp"

#include <algorithm>

namespace granflow::dem {

void NearPairs::reset(int parts, std::size_t spheres) {
  // (never shrunk: a part's build count outlives a partition into fewer parts)
  parts_.resize(std::max(parts_.size(), static_cast<std::size_t>(parts)));
  for (Part& pt : parts_) {
    pt.valid = false;
    pt.testedStep = -1;
  }
  x0_.resize(spheres);
  y0_.resize(spheres);
  z0_.resize(spheres);
}

long NearPairs::builds() const {
  long n = 0;
  for (const Part& pt : parts_) n += pt.builds;
  return n;
}

const std::vector<std::uint32_t>& NearPairs::pairsOf(int part, const NeighborList& list, const Particles& p, const Box& box,
                                                     std::size_t b, std::size_t e, long step, double dt, double skin) {
  Part& pt = parts_[static_cast<std::size_t>(part)];
  const double elapsed = static_cast<double>(step - pt.builtStep) * dt;
  const bool closed = pt.testedStep == step ? pt.closed : list.mayHaveClosed(p, x0_.data(), y0_.data(), z0_.data(), b, e, elapsed, skin);
  if (!pt.valid || closed) build(part, list, p, box, b, e, step, skin);
  return pt.pairs;
}

bool NearPairs::listNeedsBuild(int part, const NeighborList& list, const Particles& p, std::size_t b, std::size_t e, long step,
                               double dt, double skin, double sinceList) {
  Part& pt = parts_[static_cast<std::size_t>(part)];
  if (!pt.valid) return list.needsBuild(p, b, e, sinceList);  // (the near list is built anyway)
  const double elapsed = static_cast<double>(step - pt.builtStep) * dt;
  const bool rebuild = list.needsBuild(p, b, e, sinceList, {x0_.data(), y0_.data(), z0_.data(), elapsed, skin}, pt.closed);
  pt.testedStep = step;
  return rebuild;
}

void NearPairs::build(int part, const NeighborList& list, const Particles& p, const Box& box, std::size_t b, std::size_t e,
                      long step, double skin) {
  Part& pt = parts_[static_cast<std::size_t>(part)];
  const auto& pairs = list.pairs();
  const auto& firstAsI = list.firstAsI();
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict z = p.z.data();
  const double* __restrict radius = p.radius.data();
  const double Lx = box.Lx > 0.0 ? box.Lx : 0.0, Ly = box.Ly > 0.0 ? box.Ly : 0.0, Lz = box.Lz > 0.0 ? box.Lz : 0.0;
  pt.pairs.clear();
  for (std::uint32_t k = firstAsI[b]; k < firstAsI[e]; ++k) {
    const Pair& pr = pairs[k];
    const double dx = Box::wrapSelect(x[pr.j] - x[pr.i], Lx), dy = Box::wrapSelect(y[pr.j] - y[pr.i], Ly),
                 dz = Box::wrapSelect(z[pr.j] - z[pr.i], Lz);
    const double reach = radius[pr.i] + radius[pr.j] + skin;
    if (pr.j >= e || dx * dx + dy * dy + dz * dz < reach * reach) pt.pairs.push_back(k);
  }
  for (std::size_t i = b; i < e; ++i) {
    x0_[i] = x[i];
    y0_[i] = y[i];
    z0_[i] = z[i];
  }
  pt.builtStep = step;
  pt.valid = true;
  ++pt.builds;
}

}  // namespace granflow::dem
