#pragma once
// Renumbering by position (what LAMMPS's atom_modify sort does): spheres that are neighbours in
// space become neighbours in memory. The engine's threads own contiguous ranges of sphere
// indices; in cell order (z slowest) a range is a layer of the flow, with few pairs reaching
// into the next one, however long the flow has mixed the spheres since they were rained.
#include <cstdint>
#include <vector>

#include "granflow/dem/Bodies.hpp"
#include "granflow/dem/NeighborList.hpp"
#include "granflow/dem/Particles.hpp"

namespace granflow::dem {

/// The order of points [first, n) by cells of side `cell` (d): z slowest, then y, then x, ties in
/// their current order, so it depends on the positions alone (never on a thread count). Points
/// [0, first) keep their places. order[k] is the current index of the point that goes to k.
/// Periodic box directions are wrapped into [0, L).
std::vector<std::uint32_t> cellOrder(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                                     const Box& box, double cell, std::size_t first);

/// The stable order of points [first, n) by their keys (key[k - first] < keys for point k, a
/// counting sort), points [0, first) in place: what cellOrder and NeighborList::buildCellOrder
/// do once they have each point's cell.
std::vector<std::uint32_t> orderByKey(const std::vector<std::uint32_t>& key, std::size_t keys, std::size_t first);

/// Every per-sphere array of p reordered: sphere k becomes the sphere order[k] was.
void reorder(Particles& p, const std::vector<std::uint32_t>& order);

/// Clumps: the bodies in cellOrder of their centres, each body's spheres kept together and in
/// their order, after the spheres that belong to no body (the base, in place). Returns the
/// spheres' order; bodyOrder receives the bodies' (bodyOrder[k] is the body that goes to k).
std::vector<std::uint32_t> bodyCellOrder(const Bodies& b, std::size_t spheres, const Box& box, double cell,
                                         std::vector<std::uint32_t>& bodyOrder);

/// The bodies reordered by bodyOrder and their spheres by sphereOrder (bodyCellOrder's pair):
/// every per-body array, the sphere ranges, the body-frame offsets and each sphere's body.
void reorder(Bodies& b, Particles& p, const std::vector<std::uint32_t>& bodyOrder, const std::vector<std::uint32_t>& sphereOrder);

/// Any per-item array reordered the same way.
template <class T>
void reorderArray(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (const std::uint32_t o : order) out.push_back(v[o]);
  v.swap(out);
}

/// The order that changes nothing: 0, 1, ..., n - 1.
std::vector<std::uint32_t> identityPermutation(std::size_t n);

/// The inverse permutation: inverse[order[k]] = k (where each item went).
std::vector<std::uint32_t> inversePermutation(const std::vector<std::uint32_t>& order);

}  // namespace granflow::dem
