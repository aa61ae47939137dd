// Points binned by the forest's leaves: an order in which each leaf's points are one
// contiguous range, leaves in the forest's curve order (the order the neighbour search, the
// tags and, later, the MPI partition share). Counting sort: O(N) after locating each point.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "grid/forest.hpp"

namespace ignis::grid {

struct Bins {
  std::vector<std::uint32_t> order;  // point order[i] is the i-th in leaf order
  std::vector<std::uint32_t> start;  // leaf k holds order[start[k] .. start[k+1])
  std::vector<std::uint32_t> leaf;   // each point's leaf
  std::size_t count(std::size_t k) const { return start[k + 1] - start[k]; }
};

// Points keep their relative order within a leaf (a stable sort), so binning an already
// binned set changes nothing. Throws std::out_of_range for a point outside the forest.
template <int D>
Bins bin_points(const Forest<D>& f, const std::vector<std::array<double, D>>& points) {
  Bins b;
  b.leaf.resize(points.size());
  b.start.assign(f.size() + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < points.size(); ++i) b.leaf[i] = static_cast<std::uint32_t>(f.locate(points[i]));
  for (std::uint32_t l : b.leaf) ++b.start[l + 1];
  for (std::size_t k = 0; k < f.size(); ++k) b.start[k + 1] += b.start[k];
  std::vector<std::uint32_t> cursor(b.start.begin(), b.start.end() - 1);
  b.order.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) b.order[cursor[b.leaf[i]]++] = static_cast<std::uint32_t>(i);
  return b;
}

}  // namespace ignis::grid
