// Neighbour search: a half list of interacting pairs (i < j, |x_i - x_j| < 2 h_ij).
#pragma once
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "particles/particle_set.hpp"

namespace ignis::sph {

struct PairList {
  std::vector<std::uint32_t> i, j;
  void clear() { i.clear(); j.clear(); }
  std::size_t size() const { return i.size(); }
};

// 1D particles stay sorted by x; XSPH or a violent impact may swap neighbours, so the order
// is checked every step and restored by a stable sort only when broken.
inline bool sort_along_x(ParticleSet<1>& p) {
  const std::size_t n = p.size();
  bool sorted = true;
  for (std::size_t a = 1; a < n && sorted; ++a) sorted = p.x[a - 1][0] <= p.x[a][0];
  if (sorted) return false;
  std::vector<std::uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0u);
  std::stable_sort(perm.begin(), perm.end(),
                   [&p](std::uint32_t a, std::uint32_t b) { return p.x[a][0] < p.x[b][0]; });
  p.permute(perm);
  return true;
}

// Sweep over x-sorted particles: j runs ahead of i while it can still be within 2 h_max.
inline void build_pairs(const ParticleSet<1>& p, PairList& pairs) {
  pairs.clear();
  const std::size_t n = p.size();
  const double h_max = n ? *std::max_element(p.h.begin(), p.h.end()) : 0.0;
  const double reach = 2.0 * h_max;
  for (std::size_t a = 0; a < n; ++a) {
    const double xa = p.x[a][0];
    for (std::size_t b = a + 1; b < n && p.x[b][0] - xa < reach; ++b) {
      const double hab = 0.5 * (p.h[a] + p.h[b]);
      if (p.x[b][0] - xa < 2.0 * hab) {
        pairs.i.push_back(static_cast<std::uint32_t>(a));
        pairs.j.push_back(static_cast<std::uint32_t>(b));
      }
    }
  }
}

// The particles within 2 h_max of a point, in an x-sorted set (for gauges).
inline std::pair<std::size_t, std::size_t> range_near(const ParticleSet<1>& p, double x,
                                                      double reach) {
  auto lo = std::lower_bound(p.x.begin(), p.x.end(), x - reach,
                             [](const Vec<1>& a, double v) { return a[0] < v; });
  auto hi = std::upper_bound(lo, p.x.end(), x + reach,
                             [](double v, const Vec<1>& a) { return v < a[0]; });
  return {static_cast<std::size_t>(lo - p.x.begin()), static_cast<std::size_t>(hi - p.x.begin())};
}

}  // namespace ignis::sph
