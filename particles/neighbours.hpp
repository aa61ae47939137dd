// Neighbour search: for every real particle, the particles b (real or ghost) with
// |x_a - x_b| < 2 h_ab = h_a + h_b, as a compressed full list.
//
// In 1D the particles are kept in x order and each scans outward from its place. In 2D and
// 3D they are binned by smoothing length into levels a factor 2 apart, each with its
// own cell grid of cell size h_max(level); every cell knows the largest h among its
// members. A particle queries each level within h_a + h_max(level), a row of cells at a
// time (one contiguous run of members, their x and h copied in that order), trimming from
// the row's ends the cells whose box lies farther than h_a + (the cell's largest h): where
// h varies smoothly the particles it tests are nearly those of a uniform search, so the
// search stays fast when h varies across the domain (it will with adaptive resolution).
// Each particle's list is
// built by that particle alone, in a fixed order (level, cell, particle), so the lists and
// every sum over them are independent of the number of threads.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "particles/particle_set.hpp"

namespace ignis::sph {

struct NeighbourList {
  std::vector<std::uint32_t> offset;  // entries of real particle a: [offset[a], offset[a+1])
  std::vector<std::uint32_t> index;   // the neighbour b of each entry
  std::size_t skipped = 0;            // particles left without a list (rest_region.hpp)
  std::size_t particles() const { return offset.empty() ? 0 : offset.size() - 1; }
  std::size_t entries() const { return index.size(); }
  // Over the particles that have a list.
  double mean() const {
    const std::size_t listed = particles() - skipped;
    return listed ? static_cast<double>(entries()) / static_cast<double>(listed) : 0.0;
  }
};

template <int D>
struct CellLevel {
  double h_max = 0, cell = 0;
  Eigen::Array<long, D, 1> dims;
  std::vector<std::uint32_t> start;   // per cell, into `members`; size cells + 1
  std::vector<std::uint32_t> members; // particle indices grouped by cell
  // x and h of each member, in `members` order: the candidates of a row of cells are read
  // as one contiguous stream.
  std::vector<Eigen::Matrix<double, D + 1, 1>> member_xh;
  std::vector<double> cell_h_max;     // the largest h of each cell's members
  Vec<D> lo, hi;                      // the box of the level's members; the grid starts at lo
};

// The search's reusable storage: the cell levels and the fixed-stride scratch lists.
template <int D>
struct NeighbourSearch {
  std::vector<CellLevel<D>> levels;
  std::vector<int> level_of;
  std::vector<std::uint32_t> cell_of;             // each particle's cell in its level
  std::vector<std::vector<std::uint32_t>> cursor;  // per level and cell, the next free slot
  std::size_t capacity = 16 * (1 << D);  // entries per particle in the scratch
  std::vector<std::uint32_t> scratch, count;
  // 1D: all particles in x order (kept from one search to the next: nearly sorted), and
  // each particle's place in it.
  std::vector<std::uint32_t> order, rank;
  double h_max = 0;
  // 1D: the largest h of each block of kBlock1d consecutive particles in x order, so that a
  // scan skips a block none of whose particles reach it (variable h: a coarse particle's h
  // would otherwise widen every fine particle's scan).
  static constexpr std::size_t kBlock1d = 16;
  std::vector<double> block_h_max;
};

namespace detail {

template <int D>
long cell_coord(double x, double lo, double cell, long dim) {
  return std::clamp(static_cast<long>(std::floor((x - lo) / cell)), 0L, dim - 1);
}

// Bins the particles of each level into its cells (a counting sort, stable in index order).
template <int D>
void bin_levels(const ParticleSet<D>& p, NeighbourSearch<D>& s) {
  const std::size_t n = p.size();
  const double h_min = n ? *std::min_element(p.h.begin(), p.h.end()) : 1.0;
  constexpr int max_levels = 8;  // a factor 2 apart: h over a factor 128
  s.level_of.resize(n);
  std::array<std::size_t, max_levels> members{};
  std::array<double, max_levels> h_max{};
  int n_levels = 1;
  std::array<Vec<D>, max_levels> box_lo, box_hi;
  box_lo.fill(Vec<D>::Constant(std::numeric_limits<double>::infinity()));
  box_hi.fill(Vec<D>::Constant(-std::numeric_limits<double>::infinity()));
  for (std::size_t a = 0; a < n; ++a) {
    const int l = std::min(max_levels - 1, std::ilogb(p.h[a] / h_min));  // floor(log2), exact
    s.level_of[a] = l;
    ++members[l];
    h_max[l] = std::max(h_max[l], p.h[a]);
    box_lo[l] = box_lo[l].cwiseMin(p.x[a]);
    box_hi[l] = box_hi[l].cwiseMax(p.x[a]);
    n_levels = std::max(n_levels, l + 1);
  }
  s.levels.resize(n_levels);
  for (int l = 0; l < n_levels; ++l) {
    auto& L = s.levels[l];
    L.h_max = h_max[l];
    L.lo = members[l] ? box_lo[l] : Vec<D>::Zero();  // an empty level: one empty cell
    L.hi = members[l] ? box_hi[l] : Vec<D>::Zero();
    // A cell of h_max, coarsened where the level is sparse in a large box (particles flying
    // apart) so that empty cells never outnumber the particles by much.
    L.cell = members[l] ? h_max[l] : 1.0;
    const Vec<D> extent = L.hi - L.lo;
    for (;;) {
      double cells = 1;
      for (int k = 0; k < D; ++k) {
        L.dims[k] = std::max(1L, static_cast<long>(std::ceil(extent[k] / L.cell)) + 1);
        cells *= static_cast<double>(L.dims[k]);
      }
      if (cells <= 4.0 * static_cast<double>(members[l]) + 64.0) break;
      L.cell *= 1.5;
    }
    long cells = 1;
    for (int k = 0; k < D; ++k) cells *= L.dims[k];
    L.start.assign(static_cast<std::size_t>(cells) + 1, 0);
    L.cell_h_max.assign(static_cast<std::size_t>(cells), 0.0);
    L.members.resize(members[l]);
  }
  auto& cell_of = s.cell_of;
  cell_of.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    auto& L = s.levels[s.level_of[a]];
    long c = 0;
    for (int k = D - 1; k >= 0; --k) c = c * L.dims[k] + cell_coord<D>(p.x[a][k], L.lo[k], L.cell, L.dims[k]);
    cell_of[a] = static_cast<std::uint32_t>(c);
    ++L.start[c + 1];
    L.cell_h_max[c] = std::max(L.cell_h_max[c], p.h[a]);
  }
  for (auto& L : s.levels) std::partial_sum(L.start.begin(), L.start.end(), L.start.begin());
  auto& cursor = s.cursor;
  cursor.resize(s.levels.size());
  for (std::size_t l = 0; l < s.levels.size(); ++l)
    cursor[l].assign(s.levels[l].start.begin(), s.levels[l].start.end() - 1);
  for (std::size_t a = 0; a < n; ++a) {
    const int l = s.level_of[a];
    s.levels[l].members[cursor[l][cell_of[a]]++] = static_cast<std::uint32_t>(a);
  }
  for (auto& L : s.levels) {
    L.member_xh.resize(L.members.size());
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < L.members.size(); ++q) {
      const std::uint32_t b = L.members[q];
      L.member_xh[q].template head<D>() = p.x[b];
      L.member_xh[q][D] = p.h[b];
    }
  }
}

// The distance from x to the interval [lo, lo + width) along one axis.
inline double gap(double x, double lo, double width) {
  return x < lo ? lo - x : (x > lo + width ? x - lo - width : 0.0);
}

// 2D and 3D (1D: find_neighbours_1d). Appends to out[0..cap) the neighbours of real
// particle a; returns how many there are (possibly more than cap, in which case only cap
// were stored). out[cap] is scratch.
template <int D>
std::size_t find_neighbours(const ParticleSet<D>& p, const NeighbourSearch<D>& s, std::size_t a,
                            std::uint32_t* out, std::size_t cap) {
  static_assert(D > 1);
  std::size_t found = 0;
  const Vec<D> xa = p.x[a];
  const double ha = p.h[a];
  for (const auto& L : s.levels) {
    if (L.members.empty()) continue;
    const double R = ha + L.h_max;
    Eigen::Array<long, D, 1> c0, c1;
    bool disjoint = false;  // the query box misses the level's members altogether
    for (int k = 0; k < D; ++k) {
      disjoint = disjoint || xa[k] + R < L.lo[k] || xa[k] - R > L.hi[k];
      c0[k] = cell_coord<D>(xa[k] - R, L.lo[k], L.cell, L.dims[k]);
      c1[k] = cell_coord<D>(xa[k] + R, L.lo[k], L.cell, L.dims[k]);
    }
    if (disjoint) continue;
    // Branch-free: about half the candidates are neighbours, an unpredictable branch.
    // Slot cap of `out` takes the writes past the capacity.
    auto scan = [&](std::uint32_t q0, std::uint32_t q1) {
      for (std::uint32_t q = q0; q < q1; ++q) {
        const auto& xh = L.member_xh[q];
        const double reach = ha + xh[D];
        const std::uint32_t b = L.members[q];
        const bool hit = ((xh.template head<D>() - xa).squaredNorm() < reach * reach) & (b != a);
        out[std::min(found, cap)] = b;
        found += hit;
      }
    };
    auto axis_gap2 = [&](int k, long i) {
      const double g = gap(xa[k], L.lo[k] + static_cast<double>(i) * L.cell, L.cell);
      return g * g;
    };
    // A row of cells i0..i1 is one range of `members`. A cell whose box is farther than
    // h_a + its largest h holds no neighbour: such cells are trimmed from the row's ends
    // (the inner ones are nearer along the row; one that has none costs only candidates).
    auto scan_row = [&](long row, double gap2_row) {
      long i0 = c0[0], i1 = c1[0];
      auto misses = [&](long i) {
        const double reach_cell = ha + L.cell_h_max[row + i];
        return gap2_row + axis_gap2(0, i) >= reach_cell * reach_cell;
      };
      while (i0 <= i1 && misses(i0)) ++i0;
      while (i1 >= i0 && misses(i1)) --i1;
      if (i0 <= i1) scan(L.start[row + i0], L.start[row + i1 + 1]);
    };
    if constexpr (D == 2) {
      for (long j = c0[1]; j <= c1[1]; ++j) scan_row(j * L.dims[0], axis_gap2(1, j));
    } else {
      for (long k = c0[2]; k <= c1[2]; ++k) {
        const double gz = axis_gap2(2, k);
        for (long j = c0[1]; j <= c1[1]; ++j)
          scan_row((k * L.dims[1] + j) * L.dims[0], gz + axis_gap2(1, j));
      }
    }
  }
  return found;
}

// 1D: the x order of all particles, restored by insertion sort (the particles of one step
// are nearly in the order of the last: linear time), and h_max.
inline void sort_order_1d(const ParticleSet<1>& p, NeighbourSearch<1>& s) {
  const std::size_t n = p.size();
  if (s.order.size() != n) {
    s.order.resize(n);
    std::iota(s.order.begin(), s.order.end(), 0u);
  }
  for (std::size_t i = 1; i < n; ++i) {
    const std::uint32_t a = s.order[i];
    const double x = p.x[a][0];
    std::size_t j = i;
    for (; j > 0 && p.x[s.order[j - 1]][0] > x; --j) s.order[j] = s.order[j - 1];
    s.order[j] = a;
  }
  s.rank.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.rank[s.order[i]] = static_cast<std::uint32_t>(i);
  s.h_max = 0;
  for (double h : p.h) s.h_max = std::max(s.h_max, h);
  const std::size_t B = NeighbourSearch<1>::kBlock1d;
  s.block_h_max.assign((n + B - 1) / B, 0.0);
  for (std::size_t i = 0; i < n; ++i) s.block_h_max[i / B] = std::max(s.block_h_max[i / B], p.h[s.order[i]]);
}

// 1D: the neighbours of a, scanning outward from its place in x order, left then right.
inline std::size_t find_neighbours_1d(const ParticleSet<1>& p, const NeighbourSearch<1>& s,
                                      std::size_t a, std::uint32_t* out, std::size_t cap) {
  std::size_t found = 0;
  const double xa = p.x[a][0], ha = p.h[a], reach_max = ha + s.h_max;
  auto test = [&](std::uint32_t b) {
    if (std::abs(p.x[b][0] - xa) < ha + p.h[b]) {
      if (found < cap) out[found] = b;
      ++found;
    }
  };
  const std::size_t i = s.rank[a], n = s.order.size(), B = NeighbourSearch<1>::kBlock1d;
  // Outward in x order; a block whose nearest remaining particle is beyond ha + its largest h
  // holds no neighbour (the others in it are farther still) and is skipped whole.
  for (std::size_t j = i; j > 0;) {
    const double gap = xa - p.x[s.order[j - 1]][0];
    if (gap >= reach_max) break;
    if (gap >= ha + s.block_h_max[(j - 1) / B]) {
      j = (j - 1) / B * B;
      continue;
    }
    test(s.order[--j]);
  }
  for (std::size_t j = i + 1; j < n;) {
    const double gap = p.x[s.order[j]][0] - xa;
    if (gap >= reach_max) break;
    if (gap >= ha + s.block_h_max[j / B]) {
      j = (j / B + 1) * B;
      continue;
    }
    test(s.order[j++]);
  }
  return found;
}

}  // namespace detail

// The full neighbour lists of the real particles of p (ghosts included as neighbours);
// an empty one for a particle marked in `skip`.
template <int D>
void build_neighbours(const ParticleSet<D>& p, NeighbourSearch<D>& s, NeighbourList& nl,
                      const std::uint8_t* skip = nullptr) {
  if constexpr (D == 1) detail::sort_order_1d(p, s);
  else detail::bin_levels(p, s);
  const std::size_t n = p.n_real;
  s.count.assign(n, 0);
  for (;;) {
    const std::size_t stride = s.capacity + 1;
    s.scratch.resize(n * stride);
    std::size_t most = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(max : most)
    for (std::size_t a = 0; a < n; ++a) {
      std::uint32_t* out = s.scratch.data() + a * stride;
      if (skip && skip[a]) {
        s.count[a] = 0;
        continue;
      }
      if constexpr (D == 1)
        s.count[a] = static_cast<std::uint32_t>(detail::find_neighbours_1d(p, s, a, out, s.capacity));
      else
        s.count[a] = static_cast<std::uint32_t>(detail::find_neighbours(p, s, a, out, s.capacity));
      most = std::max<std::size_t>(most, s.count[a]);
    }
    if (most <= s.capacity) break;
    s.capacity = most + most / 4 + 1;
  }
  nl.skipped = skip ? static_cast<std::size_t>(std::count(skip, skip + n, std::uint8_t{1})) : 0;
  nl.offset.resize(n + 1);
  nl.offset[0] = 0;
  for (std::size_t a = 0; a < n; ++a) nl.offset[a + 1] = nl.offset[a] + s.count[a];
  nl.index.resize(nl.offset[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a)
    std::copy_n(s.scratch.data() + a * (s.capacity + 1), s.count[a], nl.index.data() + nl.offset[a]);
}

// Bit-interleaved (Morton) key of integer cell coordinates, `bits` per axis.
template <int D>
std::uint64_t morton_key(const Eigen::Array<std::uint32_t, D, 1>& c, int bits) {
  std::uint64_t key = 0;
  for (int b = bits - 1; b >= 0; --b)
    for (int k = D - 1; k >= 0; --k) key = (key << 1) | ((c[k] >> b) & 1u);
  return key;
}

// A frame of the Morton curve: integer cells of side 1 / inv_cell from `lo`, `bits` of
// them per axis. Set to a forest's brick corner and finest cell (coupling::curve_frame_of),
// its keys order points as the forest orders its leaves, so that each leaf's points are one
// contiguous range: one order for the neighbour search and the bins.
template <int D>
struct CurveFrame {
  Vec<D> lo;
  double inv_cell;
  int bits;
};

// The frame of the particles' own bounding cube, as many bits per axis as a key holds.
template <int D>
CurveFrame<D> bounding_frame(const ParticleSet<D>& p) {
  constexpr int bits = D == 1 ? 63 : (D == 2 ? 31 : 21);
  Vec<D> lo = p.x[0], hi = p.x[0];
  for (const auto& x : p.x) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double extent = std::max((hi - lo).maxCoeff(), 1e-300);
  return {lo, (std::ldexp(1.0, bits) - 1.0) / extent, bits};
}

// x's key on the frame's curve; a point beyond the frame takes its nearest cell's.
template <int D>
std::uint64_t curve_key(const Vec<D>& x, const CurveFrame<D>& f) {
  const double last = std::ldexp(1.0, f.bits) - 1.0;
  const auto cell = [&](int k) { return std::clamp((x[k] - f.lo[k]) * f.inv_cell, 0.0, last); };
  if constexpr (D == 1) {
    return static_cast<std::uint64_t>(cell(0));
  } else {
    Eigen::Array<std::uint32_t, D, 1> c;
    for (int k = 0; k < D; ++k) c[k] = static_cast<std::uint32_t>(cell(k));
    return morton_key<D>(c, f.bits);
  }
}

// Reorders the real particles (no ghosts present) along a Morton curve, the frame's or
// that of their bounding cube, so that neighbours in space are near in memory. Ties keep
// their order: the result is deterministic. Returns the permutation: new particle i is old
// particle perm[i].
template <int D>
std::vector<std::uint32_t> sort_along_curve(ParticleSet<D>& p, const CurveFrame<D>* frame = nullptr) {
  const std::size_t n = p.size();
  if (n < 2) return std::vector<std::uint32_t>(n, 0u);
  const CurveFrame<D> f = frame ? *frame : bounding_frame(p);
  std::vector<std::uint64_t> key(n);
  for (std::size_t a = 0; a < n; ++a) key[a] = curve_key<D>(p.x[a], f);
  std::vector<std::uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0u);
  std::stable_sort(perm.begin(), perm.end(),
                   [&key](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  p.permute(perm);
  return perm;
}

}  // namespace ignis::sph
