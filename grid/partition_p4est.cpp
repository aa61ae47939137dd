// The partition on p4est (and, through p4est_to_p8est.h, on p8est: partition_p8est.cpp).
#ifndef P4_TO_P8
#include <p4est_algorithms.h>
#include <p4est_bits.h>
#include <p4est_communication.h>
#include <p4est_extended.h>
#include <p4est_ghost.h>
#else
#include <p8est_algorithms.h>
#include <p8est_bits.h>
#include <p8est_communication.h>
#include <p8est_extended.h>
#include <p8est_ghost.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "grid/p4est_brick.hpp"
#include "grid/p4est_session.hpp"
#include "grid/partition.hpp"

namespace ignis::grid {
namespace {

constexpr int kD = P4EST_DIM;

int leaf_weight(p4est_t*, p4est_topidx_t, p4est_quadrant_t* q) {
  return *static_cast<const int*>(q->p.user_data);
}

}  // namespace

template <>
double Box<kD>::distance(const std::array<double, kD>& x) const {
  double d2 = 0;
  for (int k = 0; k < kD; ++k) {
    const double out = std::max({lo[k] - x[k], x[k] - hi[k], 0.0});
    d2 += out * out;
  }
  return std::sqrt(d2);
}

template <>
double periodic_distance<kD>(const Box<kD>& b, const std::array<double, kD>& x, const Periods<kD>& period) {
  double d2 = 0;
  for (int k = 0; k < kD; ++k) {
    auto out = [&](double y) { return std::max({b.lo[k] - y, y - b.hi[k], 0.0}); };
    double o = out(x[k]);
    if (period[k] > 0) o = std::min({o, out(x[k] - period[k]), out(x[k] + period[k])});
    d2 += o * o;
  }
  return std::sqrt(d2);
}

template <>
struct Partition<kD>::Impl : detail::Brick<kD> {
  p4est_t* forest = nullptr;
  std::array<double, kD> lo{}, tree_size{};
  std::array<bool, kD> periodic{};
  int level = 0;

  ~Impl() {
    if (forest) p4est_destroy(forest);
  }
  // The leaf's box; a leaf on the brick's outer face reaches to infinity through it, unless
  // the face is periodic.
  Box<kD> box(p4est_topidx_t t, const p4est_quadrant_t* q) const {
    const auto v = corner(t, q);
    const double cells = std::ldexp(1.0, level);
    constexpr double inf = std::numeric_limits<double>::infinity();
    Box<kD> b;
    for (int k = 0; k < kD; ++k) {
      const double leaf = std::ldexp(tree_size[k], -level);
      const long g = std::lround(v[k] * cells);  // the leaf's index along axis k
      const bool first = g == 0, last = g + 1 == static_cast<long>(trees[k]) * std::lround(cells);
      b.lo[k] = first && !periodic[k] ? -inf : lo[k] + leaf * static_cast<double>(g);
      b.hi[k] = last && !periodic[k] ? inf : lo[k] + leaf * static_cast<double>(g + 1);
    }
    return b;
  }
  // The tree and the leaf (at the partition's level) holding x, wrapped into the period
  // along a periodic axis, clamped into the brick along the others.
  std::pair<p4est_topidx_t, p4est_quadrant_t> locate(const std::array<double, kD>& x) const {
    p4est_quadrant_t q;
    std::memset(&q, 0, sizeof q);
    q.level = static_cast<std::int8_t>(level);
    const long cells = 1L << level;
    std::size_t index = 0;
    std::array<p4est_qcoord_t, kD> c{};
    for (int k = kD - 1; k >= 0; --k) {
      double u = (x[k] - lo[k]) / tree_size[k];  // in trees
      if (periodic[k] && std::isfinite(u)) u -= static_cast<double>(trees[k]) * std::floor(u / trees[k]);
      const long total = static_cast<long>(trees[k]) * cells;
      long g = std::isfinite(u) ? static_cast<long>(std::floor(u * static_cast<double>(cells)))
                                : (u > 0 ? total - 1 : 0);
      g = std::clamp(g, 0L, total - 1);
      index = index * static_cast<std::size_t>(trees[k]) + static_cast<std::size_t>(g / cells);
      c[k] = static_cast<p4est_qcoord_t>(g % cells) * P4EST_QUADRANT_LEN(level);
    }
    q.x = c[0];
    q.y = c[1];
#ifdef P4_TO_P8
    q.z = c[2];
#endif
    return {tree_at[index], q};
  }
};

template <>
void Partition<kD>::refresh();

template <>
Partition<kD>::Partition(MPI_Comm comm, const std::array<double, kD>& lo, const std::array<double, kD>& tree_size,
                         const std::array<int, kD>& trees, int level, const std::array<bool, kD>& periodic)
    : impl_(std::make_unique<Impl>()) {
  bool ok = level >= 0 && level <= 20;
  for (int k = 0; k < kD; ++k) ok = ok && trees[k] >= 1 && tree_size[k] > 0;
  if (!ok)
    throw std::invalid_argument("grid::Partition: needs tree_size > 0, trees >= 1 per axis, 0 <= level <= 20");
  ensure_p4est();
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &ranks_);
  impl_->lo = lo;
  impl_->tree_size = tree_size;
  impl_->periodic = periodic;
  impl_->level = level;
  leaf_size_ = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kD; ++k) {
    leaf_size_ = std::min(leaf_size_, std::ldexp(tree_size[k], -level));
    periods_[k] = periodic[k] ? tree_size[k] * trees[k] : 0.0;
  }
  impl_->build(trees, periodic);
  impl_->forest = p4est_new_ext(comm, impl_->conn, 0, level, 1, sizeof(int), nullptr, nullptr);
  refresh();
}

template <>
Partition<kD>::~Partition() = default;
template <>
Partition<kD>::Partition(Partition&&) noexcept = default;
template <>
Partition<kD>& Partition<kD>::operator=(Partition&&) noexcept = default;

template <>
void Partition<kD>::refresh() {
  p4est_t* p = impl_->forest;
  leaves_.resize(static_cast<std::size_t>(p->local_num_quadrants));
  for (p4est_topidx_t t = p->first_local_tree; t <= p->last_local_tree; ++t) {
    p4est_tree_t* tree = p4est_tree_array_index(p->trees, t);
    for (std::size_t i = 0; i < tree->quadrants.elem_count; ++i)
      leaves_[static_cast<std::size_t>(tree->quadrants_offset) + i] =
          impl_->box(t, p4est_quadrant_array_index(&tree->quadrants, i));
  }
}

template <>
int Partition<kD>::owner(const std::array<double, kD>& x) const {
  const auto [t, q] = impl_->locate(x);
  return p4est_comm_find_owner(impl_->forest, t, &q, rank_);
}

template <>
long Partition<kD>::local_leaf(const std::array<double, kD>& x) const {
  const auto [t, q] = impl_->locate(x);
  p4est_t* p = impl_->forest;
  if (t < p->first_local_tree || t > p->last_local_tree) return -1;
  p4est_tree_t* tree = p4est_tree_array_index(p->trees, t);
  if (tree->quadrants.elem_count == 0) return -1;
  // The forest is uniform: a tree's local leaves are consecutive in its linear order.
  const auto* first = p4est_quadrant_array_index(&tree->quadrants, 0);
  const std::uint64_t id = p4est_quadrant_linear_id(&q, impl_->level);
  const std::uint64_t id0 = p4est_quadrant_linear_id(first, impl_->level);
  if (id < id0 || id - id0 >= tree->quadrants.elem_count) return -1;
  return static_cast<long>(tree->quadrants_offset) + static_cast<long>(id - id0);
}

template <>
void Partition<kD>::repartition(const std::vector<int>& weights) {
  p4est_t* p = impl_->forest;
  if (weights.size() != leaves_.size())
    throw std::invalid_argument("grid::Partition::repartition: " + std::to_string(weights.size()) +
                                " weights for " + std::to_string(leaves_.size()) + " leaves");
  long total = 0;
  for (p4est_topidx_t t = p->first_local_tree; t <= p->last_local_tree; ++t) {
    p4est_tree_t* tree = p4est_tree_array_index(p->trees, t);
    for (std::size_t i = 0; i < tree->quadrants.elem_count; ++i) {
      const int w = weights[static_cast<std::size_t>(tree->quadrants_offset) + i];
      if (w < 0) throw std::invalid_argument("grid::Partition::repartition: a negative weight");
      *static_cast<int*>(p4est_quadrant_array_index(&tree->quadrants, i)->p.user_data) = w;
      total += w;
    }
  }
  long global = 0;
  MPI_Allreduce(&total, &global, 1, MPI_LONG, MPI_SUM, p->mpicomm);
  p4est_partition_ext(p, 0, global > 0 ? leaf_weight : nullptr);
  refresh();
}

template <>
std::vector<long> Partition<kD>::split() const {
  const p4est_t* p = impl_->forest;
  std::vector<long> n(static_cast<std::size_t>(ranks_));
  for (int r = 0; r < ranks_; ++r)
    n[static_cast<std::size_t>(r)] = static_cast<long>(p->global_first_quadrant[r + 1] - p->global_first_quadrant[r]);
  return n;
}

template <>
void Partition<kD>::split_as(const std::vector<long>& leaves_per_rank) {
  p4est_t* p = impl_->forest;
  long total = 0;
  for (long n : leaves_per_rank) total += n;
  if (leaves_per_rank.size() != static_cast<std::size_t>(ranks_) || total != static_cast<long>(p->global_num_quadrants) ||
      std::any_of(leaves_per_rank.begin(), leaves_per_rank.end(), [](long n) { return n < 0; }))
    throw std::invalid_argument("grid::Partition::split_as: a split of " + std::to_string(total) + " leaves over " +
                                std::to_string(leaves_per_rank.size()) + " ranks for a forest of " +
                                std::to_string(p->global_num_quadrants) + " over " + std::to_string(ranks_));
  std::vector<p4est_locidx_t> given(leaves_per_rank.begin(), leaves_per_rank.end());
  p4est_partition_given(p, given.data());
  refresh();
}

template <>
std::vector<Partition<kD>::Neighbour> Partition<kD>::neighbours() const {
  p4est_t* p = impl_->forest;
  p4est_ghost_t* g = p4est_ghost_new(p, P4EST_CONNECT_FULL);
  std::vector<Neighbour> out;
  for (int q = 0; q < ranks_; ++q) {
    const auto m0 = g->mirror_proc_offsets[q], m1 = g->mirror_proc_offsets[q + 1];
    const auto g0 = g->proc_offsets[q], g1 = g->proc_offsets[q + 1];
    if (q == rank_ || (m0 == m1 && g0 == g1)) continue;
    Neighbour n{q, {}, {}};
    for (auto i = m0; i < m1; ++i) {
      const auto* m = p4est_quadrant_array_index(&g->mirrors, static_cast<std::size_t>(g->mirror_proc_mirrors[i]));
      n.mirrors.push_back(static_cast<std::uint32_t>(m->p.piggy3.local_num));
    }
    for (auto i = g0; i < g1; ++i) {
      const auto* gq = p4est_quadrant_array_index(&g->ghosts, static_cast<std::size_t>(i));
      n.ghosts.push_back(impl_->box(gq->p.piggy3.which_tree, gq));
    }
    out.push_back(std::move(n));
  }
  p4est_ghost_destroy(g);
  return out;
}

}  // namespace ignis::grid
