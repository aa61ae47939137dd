// The partition of a distributed run: a p4est (2D) or p8est (3D) forest over the scene's
// box, uniform at one level, its leaves split among the ranks along the space-filling curve
// by p4est_partition with weights per leaf (the particles there). A rank owns the particles
// in its leaves; its ghost layer (p4est_ghost, full connectivity) names the ranks next to it
// and their leaves that touch its own. Boundary leaves reach to infinity outwards, so a
// particle that leaves the box still has an owner (the rank of the nearest boundary leaf).
// Along a periodic axis the brick is one period, joined end to end by p4est's connectivity:
// the ghost layer then holds the leaves across the period, a position is wrapped into the
// period before it is located, and distances are to a box's nearest periodic image.
// Cells only: the particles are the caller's (parallel/domain.hpp).
#pragma once
#include <mpi.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace ignis::grid {

template <int D>
struct Box {
  std::array<double, D> lo{}, hi{};  // +-infinity on the brick's outer faces
  double distance(const std::array<double, D>& x) const;  // 0 inside
};

// The periods of a brick: along axis k, 0 (not periodic) or the period's length.
template <int D>
using Periods = std::array<double, D>;

// How far x lies from the nearest periodic image of b (0 inside).
template <int D>
double periodic_distance(const Box<D>& b, const std::array<double, D>& x, const Periods<D>& period);

template <int D>
class Partition {
 public:
  // A brick of trees_per_axis trees from lo, tree_size[k] long along axis k, each refined
  // uniformly to `level`, periodic along the axes in `periodic`; collective over comm.
  // Throws std::invalid_argument on a bad brick.
  Partition(MPI_Comm comm, const std::array<double, D>& lo, const std::array<double, D>& tree_size,
            const std::array<int, D>& trees_per_axis, int level, const std::array<bool, D>& periodic = {});
  ~Partition();
  Partition(Partition&&) noexcept;
  Partition& operator=(Partition&&) noexcept;

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  // The leaves' shortest side, and their periods (0 along an axis that has none).
  double leaf_size() const { return leaf_size_; }
  const Periods<D>& periods() const { return periods_; }
  // This rank's leaves, in curve order.
  const std::vector<Box<D>>& leaves() const { return leaves_; }

  // The rank that owns x.
  int owner(const std::array<double, D>& x) const;
  // This rank's leaf holding x, or -1 when another rank owns x.
  long local_leaf(const std::array<double, D>& x) const;

  // New split with these weights per local leaf (each >= 0; collective). Leaves with no
  // weight cost nothing, so every rank gets about the same total weight.
  void repartition(const std::vector<int>& weights);
  // The split as leaves per rank, in rank order (for a checkpoint), and a split made so
  // again (collective; the same brick and level on as many ranks).
  std::vector<long> split() const;
  void split_as(const std::vector<long>& leaves_per_rank);

  // The ranks next to this one: its leaves in their ghost layer (mirrors, local indices)
  // and their leaves in this rank's (boxes). Collective.
  struct Neighbour {
    int rank;
    std::vector<std::uint32_t> mirrors;
    std::vector<Box<D>> ghosts;
  };
  std::vector<Neighbour> neighbours() const;

 private:
  struct Impl;
  void refresh();
  std::unique_ptr<Impl> impl_;
  std::vector<Box<D>> leaves_;
  int rank_ = 0, ranks_ = 1;
  double leaf_size_ = 0;
  Periods<D> periods_{};
};

}  // namespace ignis::grid
