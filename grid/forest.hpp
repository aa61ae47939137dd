// The adaptive background grid: a forest of cubic trees (a brick of trees_per_axis trees of
// side tree_size from `lo`), each refined as a dyadic tree, quadtree or octree. 1D is a
// dyadic tree of ignis's own; 2D and 3D are p4est and p8est (grid/forest_p4est.cpp compiled
// twice, as p4est itself is). This room knows cells, not SPH: leaves, their levels and
// boxes, their face neighbours, the leaf holding a point, and adaptation by per-leaf tags
// within level bounds, always 2:1 balanced, with the map that carries per-leaf data across.
// Leaves are numbered in the forest's space-filling-curve order. Only grid/ includes p4est.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace ignis::grid {

template <int D>
struct Leaf {
  int level = 0;
  std::array<double, D> lo{};  // the lower corner
  double size = 0;             // the side of the (cubic) leaf
};

// Two leaves sharing (part of) a face: `low` below, `high` above it along `axis`. A face
// between a leaf and two (2D) or four (3D) smaller ones is one pair per smaller leaf.
struct Face {
  std::uint32_t low, high;
  int axis;
};

// Where each new leaf's data come from after adapt(): old leaves [first, first + count),
// consecutive in the old order: one (kept, or a child of a refined leaf) or a family of 2^D
// (merged). An intensive field carries over as the source's value or the family's volume
// mean, which keeps its integral.
struct AdaptMap {
  std::vector<std::uint32_t> first;
  std::vector<std::uint8_t> count;
};

template <int D>
class Forest {
 public:
  Forest(const std::array<double, D>& lo, double tree_size, const std::array<int, D>& trees_per_axis,
         int min_level, int max_level);
  ~Forest();
  Forest(Forest&&) noexcept;
  Forest& operator=(Forest&&) noexcept;

  std::size_t size() const { return leaves_.size(); }
  const Leaf<D>& leaf(std::size_t k) const { return leaves_[k]; }
  const std::vector<Leaf<D>>& leaves() const { return leaves_; }
  const std::vector<Face>& faces() const { return faces_; }
  int min_level() const { return min_level_; }
  int max_level() const { return max_level_; }
  // The brick: its lower corner, the side of a tree, and the trees along each axis.
  const std::array<double, D>& lo() const { return lo_; }
  double tree_size() const { return tree_size_; }
  const std::array<int, D>& trees() const { return trees_; }

  // Per leaf: +1 refine (below max_level), -1 coarsen (a whole family tagged -1, above
  // min_level), 0 keep; then 2:1 balance across faces, edges and corners (which only
  // refines). Throws std::invalid_argument if tags.size() != size().
  AdaptMap adapt(const std::vector<int>& tags);

  // The leaf that holds x (a point on a shared face belongs to the upper leaf); throws
  // std::out_of_range for a point outside the brick.
  std::size_t locate(const std::array<double, D>& x) const;

 private:
  struct Impl;
  void refresh();  // leaves_ and faces_ from the backend
  std::unique_ptr<Impl> impl_;
  std::vector<Leaf<D>> leaves_;
  std::vector<Face> faces_;
  int min_level_, max_level_;
  std::array<double, D> lo_;
  double tree_size_;
  std::array<int, D> trees_;
};

}  // namespace ignis::grid
