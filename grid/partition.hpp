// The partition of a distributed run: a p4est (2D) or p8est (3D) forest over the scene's
// box, uniform at one level, its leaves split among the ranks along the space-filling curve
// by p4est_partition with weights per leaf (the particles there). A rank owns the particles
// in its leaves; its ghost layer (p4est_ghost, full connectivity) names the ranks next to it
// and their leaves that touch its own. Boundary leaves reach to infinity outwards, so a
// particle that leaves the box still has an owner (the rank of the nearest boundary leaf).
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

template <int D>
class Partition {
 public:
  // A brick of trees_per_axis trees of side tree_size from lo, each refined uniformly to
  // `level`; collective over comm. Throws std::invalid_argument on a bad brick.
  Partition(MPI_Comm comm, const std::array<double, D>& lo, double tree_size,
            const std::array<int, D>& trees_per_axis, int level);
  ~Partition();
  Partition(Partition&&) noexcept;
  Partition& operator=(Partition&&) noexcept;

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  double leaf_size() const { return leaf_size_; }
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
};

}  // namespace ignis::grid
