#include "granflow/dem/SpatialOrder.hpp"

#include <algorithm>
#include <cmath>

namespace granflow::dem {

std::vector<std::uint32_t> cellOrder(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                                     const Box& box, double cell, std::size_t first) {
  const std::size_t n = x.size();
  if (first >= n) return identityPermutation(n);
  const std::vector<double>* pos[3] = {&x, &y, &z};
  const double L[3] = {box.Lx, box.Ly, box.Lz};
  double origin[3] = {0.0, 0.0, 0.0};
  std::size_t nc[3] = {1, 1, 1};
  for (int a = 0; a < 3; ++a) {
    const auto& c = *pos[a];
    if (L[a] > 0.0) {
      nc[a] = static_cast<std::size_t>(std::max(1.0, std::floor(L[a] / cell)));
    } else {
      const auto [lo, hi] = std::minmax_element(c.begin() + static_cast<long>(first), c.end());
      origin[a] = *lo;
      nc[a] = static_cast<std::size_t>(std::floor((*hi - *lo) / cell)) + 1;
    }
  }
  const double size[3] = {L[0] > 0.0 ? L[0] / static_cast<double>(nc[0]) : cell, L[1] > 0.0 ? L[1] / static_cast<double>(nc[1]) : cell,
                          L[2] > 0.0 ? L[2] / static_cast<double>(nc[2]) : cell};
  auto index = [&](int a, double v) {
    double u = v - origin[a];
    if (L[a] > 0.0) u -= L[a] * std::floor(u / L[a]);
    return std::min(static_cast<std::size_t>(std::max(u / size[a], 0.0)), nc[a] - 1);
  };
  std::vector<std::uint32_t> cellOf(n - first);
  for (std::size_t k = first; k < n; ++k)
    cellOf[k - first] = static_cast<std::uint32_t>((index(2, z[k]) * nc[1] + index(1, y[k])) * nc[0] + index(0, x[k]));
  return orderByKey(cellOf, nc[0] * nc[1] * nc[2], first);
}

std::vector<std::uint32_t> orderByKey(const std::vector<std::uint32_t>& key, std::size_t keys, std::size_t first) {
  std::vector<std::uint32_t> order = identityPermutation(first + key.size());
  std::vector<std::size_t> start(keys + 1, 0);
  for (const std::uint32_t c : key) ++start[c + 1];
  for (std::size_t c = 0; c < keys; ++c) start[c + 1] += start[c];
  for (std::size_t k = 0; k < key.size(); ++k) order[first + start[key[k]]++] = static_cast<std::uint32_t>(first + k);
  return order;
}

void reorder(Particles& p, const std::vector<std::uint32_t>& order) {
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz, &p.radius,
                  &p.mass, &p.invMass, &p.invInertia})
    reorderArray(*v, order);
  if (!p.body.empty()) reorderArray(p.body, order);
}

std::vector<std::uint32_t> bodyCellOrder(const Bodies& b, std::size_t spheres, const Box& box, double cell,
                                         std::vector<std::uint32_t>& bodyOrder) {
  bodyOrder = cellOrder(b.x, b.y, b.z, box, cell, 0);
  std::vector<std::uint32_t> order = identityPermutation(b.firstParticle);
  order.reserve(spheres);
  for (const std::uint32_t o : bodyOrder)
    for (std::uint32_t k = 0; k < b.count[o]; ++k) order.push_back(b.first[o] + k);
  return order;
}

void reorder(Bodies& b, Particles& p, const std::vector<std::uint32_t>& bodyOrder, const std::vector<std::uint32_t>& sphereOrder) {
  reorderArray(b.x, bodyOrder); reorderArray(b.y, bodyOrder); reorderArray(b.z, bodyOrder);
  reorderArray(b.vx, bodyOrder); reorderArray(b.vy, bodyOrder); reorderArray(b.vz, bodyOrder);
  reorderArray(b.q, bodyOrder); reorderArray(b.L, bodyOrder);
  reorderArray(b.fx, bodyOrder); reorderArray(b.fy, bodyOrder); reorderArray(b.fz, bodyOrder);
  reorderArray(b.torque, bodyOrder); reorderArray(b.mass, bodyOrder); reorderArray(b.invMass, bodyOrder);
  reorderArray(b.inertia, bodyOrder); reorderArray(b.count, bodyOrder);
  std::uint32_t next = static_cast<std::uint32_t>(b.firstParticle);
  for (std::size_t k = 0; k < b.size(); ++k) {
    b.first[k] = next;
    next += b.count[k];
  }
  std::vector<Vector3> offset;
  offset.reserve(b.offset.size());
  for (std::size_t k = b.firstParticle; k < sphereOrder.size(); ++k) offset.push_back(b.offset[sphereOrder[k] - b.firstParticle]);
  b.offset.swap(offset);
  reorder(p, sphereOrder);
  const std::vector<std::uint32_t> to = inversePermutation(bodyOrder);
  for (auto& id : p.body)
    if (id >= 0) id = static_cast<std::int32_t>(to[static_cast<std::size_t>(id)]);
}

std::vector<std::uint32_t> identityPermutation(std::size_t n) {
  std::vector<std::uint32_t> o(n);
  for (std::size_t k = 0; k < n; ++k) o[k] = static_cast<std::uint32_t>(k);
  return o;
}

std::vector<std::uint32_t> inversePermutation(const std::vector<std::uint32_t>& order) {
  std::vector<std::uint32_t> inverse(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) inverse[order[k]] = static_cast<std::uint32_t>(k);
  return inverse;
}

}  // namespace granflow::dem
