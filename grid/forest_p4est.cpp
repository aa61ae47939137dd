// The 2D forest on p4est (and, through p4est_to_p8est.h, the 3D one on p8est: see
// forest_p8est.cpp). Each quadrant carries where its data come from (Source) through
// coarsening, refinement and balance, which the replace callback keeps up to date.
#ifndef P4_TO_P8
#include <p4est_bits.h>
#include <p4est_extended.h>
#include <p4est_iterate.h>
#include <p4est_search.h>
#else
#include <p8est_bits.h>
#include <p8est_extended.h>
#include <p8est_iterate.h>
#include <p8est_search.h>
#endif

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "grid/forest.hpp"
#include "grid/p4est_brick.hpp"
#include "grid/p4est_session.hpp"

namespace ignis::grid {
namespace {

constexpr int kD = P4EST_DIM;

struct Source {
  std::int64_t first;
  std::int32_t count;
};

Source& source(p4est_quadrant_t* q) { return *static_cast<Source*>(q->p.user_data); }

struct AdaptContext {
  const std::vector<int>* tags;
  int min_level, max_level;
};

int refine_tagged(p4est_t* p, p4est_topidx_t, p4est_quadrant_t* q) {
  const auto& c = *static_cast<const AdaptContext*>(p->user_pointer);
  const Source& s = source(q);
  return s.count == 1 && (*c.tags)[static_cast<std::size_t>(s.first)] > 0 && q->level < c.max_level;
}

int coarsen_tagged(p4est_t* p, p4est_topidx_t, p4est_quadrant_t* family[]) {
  const auto& c = *static_cast<const AdaptContext*>(p->user_pointer);
  if (family[0]->level <= c.min_level) return 0;
  for (int k = 0; k < P4EST_CHILDREN; ++k) {
    const Source& s = source(family[k]);
    if (s.count != 1 || (*c.tags)[static_cast<std::size_t>(s.first)] >= 0) return 0;
  }
  return 1;
}

// New quadrants take the source of what they replace: a child its parent's, a merged parent
// its family of consecutive old leaves.
void carry_source(p4est_t*, p4est_topidx_t, int n_out, p4est_quadrant_t* out[], int n_in,
                  p4est_quadrant_t* in[]) {
  Source s = source(out[0]);
  if (n_out > 1) s.count = n_out;
  for (int k = 0; k < n_in; ++k) source(in[k]) = s;
}

p4est_locidx_t local_index(p4est_t* p, p4est_topidx_t tree, p4est_locidx_t quadid) {
  return p4est_tree_array_index(p->trees, tree)->quadrants_offset + quadid;
}

void collect_face(p4est_iter_face_info_t* info, void* user) {
  auto& faces = *static_cast<std::vector<Face>*>(user);
  if (info->sides.elem_count != 2) return;  // the brick's boundary
  auto* a = p4est_iter_fside_array_index_int(&info->sides, 0);
  auto* b = p4est_iter_fside_array_index_int(&info->sides, 1);
  if (a->face % 2 == 0) std::swap(a, b);  // a: the side whose upper face this is
  const int axis = a->face / 2;
  auto leaves_of = [info](p4est_iter_face_side_t* s, p4est_locidx_t* out) {
    if (!s->is_hanging) {
      out[0] = local_index(info->p4est, s->treeid, s->is.full.quadid);
      return 1;
    }
    for (int k = 0; k < P4EST_HALF; ++k) out[k] = local_index(info->p4est, s->treeid, s->is.hanging.quadid[k]);
    return P4EST_HALF;
  };
  p4est_locidx_t low[P4EST_HALF], high[P4EST_HALF];
  const int n_low = leaves_of(a, low), n_high = leaves_of(b, high);
  for (int i = 0; i < n_low; ++i)
    for (int j = 0; j < n_high; ++j)
      faces.push_back({static_cast<std::uint32_t>(low[i]), static_cast<std::uint32_t>(high[j]), axis});
}

}  // namespace

template <>
struct Forest<kD>::Impl : detail::Brick<kD> {
  p4est_t* forest = nullptr;
  std::array<double, kD> lo{};
  double tree_size = 0;

  ~Impl() {
    if (forest) p4est_destroy(forest);
  }
};

template <>
void Forest<kD>::refresh();

template <>
Forest<kD>::Forest(const std::array<double, kD>& lo, double tree_size, const std::array<int, kD>& trees,
                   int min_level, int max_level)
    : impl_(std::make_unique<Impl>()), min_level_(min_level), max_level_(max_level),
      lo_(lo), tree_size_(tree_size), trees_(trees) {
  bool ok = tree_size > 0 && min_level >= 0 && max_level >= min_level && max_level <= P4EST_QMAXLEVEL;
  for (int t : trees) ok = ok && t >= 1;
  if (!ok)
    throw std::invalid_argument("grid::Forest: needs tree_size > 0, trees >= 1 per axis, 0 <= min_level <= "
                                "max_level <= " + std::to_string(P4EST_QMAXLEVEL));
  ensure_p4est();
  impl_->lo = lo;
  impl_->tree_size = tree_size;
  impl_->build(trees);
  impl_->forest = p4est_new_ext(MPI_COMM_SELF, impl_->conn, 0, min_level, 1, sizeof(Source), nullptr, nullptr);
  refresh();
}

#include "grid/forest_members.hpp"  // NOLINT: inside the namespace, now that Impl is known

template <>
void Forest<kD>::refresh() {
  p4est_t* p = impl_->forest;
  leaves_.resize(static_cast<std::size_t>(p->local_num_quadrants));
  for (p4est_topidx_t t = p->first_local_tree; t <= p->last_local_tree; ++t) {
    p4est_tree_t* tree = p4est_tree_array_index(p->trees, t);
    for (std::size_t i = 0; i < tree->quadrants.elem_count; ++i) {
      const auto* q = p4est_quadrant_array_index(&tree->quadrants, i);
      const auto v = impl_->corner(t, q);
      Leaf<kD>& l = leaves_[static_cast<std::size_t>(tree->quadrants_offset) + i];
      l.level = q->level;
      l.size = std::ldexp(impl_->tree_size, -q->level);
      for (int k = 0; k < kD; ++k) l.lo[k] = impl_->lo[k] + impl_->tree_size * v[k];
    }
  }
  faces_.clear();
#ifndef P4_TO_P8
  p4est_iterate(p, nullptr, &faces_, nullptr, collect_face, nullptr);
#else
  p8est_iterate(p, nullptr, &faces_, nullptr, collect_face, nullptr, nullptr);
#endif
}

template <>
AdaptMap Forest<kD>::adapt(const std::vector<int>& tags) {
  if (tags.size() != leaves_.size())
    throw std::invalid_argument("grid::Forest::adapt: " + std::to_string(tags.size()) + " tags for " +
                                std::to_string(leaves_.size()) + " leaves");
  p4est_t* p = impl_->forest;
  for (p4est_topidx_t t = p->first_local_tree; t <= p->last_local_tree; ++t) {
    p4est_tree_t* tree = p4est_tree_array_index(p->trees, t);
    for (std::size_t i = 0; i < tree->quadrants.elem_count; ++i)
      source(p4est_quadrant_array_index(&tree->quadrants, i)) = {tree->quadrants_offset + static_cast<std::int64_t>(i), 1};
  }
  AdaptContext context{&tags, min_level_, max_level_};
  p->user_pointer = &context;
  p4est_coarsen_ext(p, 0, 0, coarsen_tagged, nullptr, carry_source);
  p4est_refine_ext(p, 0, max_level_, refine_tagged, nullptr, carry_source);
  p4est_balance_ext(p, P4EST_CONNECT_FULL, nullptr, carry_source);
  p->user_pointer = nullptr;
  AdaptMap map;
  for (p4est_topidx_t t = p->first_local_tree; t <= p->last_local_tree; ++t) {
    p4est_tree_t* tree = p4est_tree_array_index(p->trees, t);
    for (std::size_t i = 0; i < tree->quadrants.elem_count; ++i) {
      const Source& s = source(p4est_quadrant_array_index(&tree->quadrants, i));
      map.first.push_back(static_cast<std::uint32_t>(s.first));
      map.count.push_back(static_cast<std::uint8_t>(s.count));
    }
  }
  refresh();
  return map;
}

template <>
std::size_t Forest<kD>::locate(const std::array<double, kD>& x) const {
  p4est_quadrant_t q;
  std::memset(&q, 0, sizeof q);
  std::size_t index = 0;
  p4est_qcoord_t c[3] = {0, 0, 0};
  const p4est_qcoord_t finest = P4EST_QUADRANT_LEN(P4EST_QMAXLEVEL);
  for (int k = kD - 1; k >= 0; --k) {
    const double v = (x[k] - impl_->lo[k]) / impl_->tree_size;
    if (!(v >= 0 && v <= impl_->trees[k]))
      throw std::out_of_range("grid::Forest::locate: the point is outside the forest");
    const int cell = std::min(static_cast<int>(v), impl_->trees[k] - 1);
    index = index * static_cast<std::size_t>(impl_->trees[k]) + static_cast<std::size_t>(cell);
    const double frac = std::min(v - cell, 1.0);
    const auto qc = static_cast<p4est_qcoord_t>(frac * P4EST_ROOT_LEN);
    c[k] = std::min(qc, P4EST_ROOT_LEN - finest) & ~(finest - 1);
  }
  q.x = c[0];
  q.y = c[1];
#ifdef P4_TO_P8
  q.z = c[2];
#endif
  q.level = P4EST_QMAXLEVEL;
  const p4est_topidx_t t = impl_->tree_at[index];
  p4est_tree_t* tree = p4est_tree_array_index(impl_->forest->trees, t);
  const ssize_t i = p4est_find_higher_bound(&tree->quadrants, &q, 0);
  if (i < 0) throw std::out_of_range("grid::Forest::locate: no leaf holds the point");
  return static_cast<std::size_t>(tree->quadrants_offset + i);
}

template class Forest<kD>;

}  // namespace ignis::grid
