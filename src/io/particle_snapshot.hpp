// A snapshot of the real particles: every field the registry (particles/fields.hpp) names
// for snapshots, and the von Mises stress of the deviator where a material has strength.
// `present` (sph::field_bits) says which optional fields the run has: over ranks, where one
// without particles has none, the same for every rank.
#pragma once
#include <cmath>
#include <type_traits>

#include "particles/particle_set.hpp"
#include "particles/strength.hpp"
#include "src/io/snapshot.hpp"

namespace ignis::io {

template <int D>
SnapshotData snapshot_of(const sph::ParticleSet<D>& p, double t, std::uint64_t present) {
  SnapshotData s;
  s.time = t;
  s.n = p.n_real;
  const std::size_t n = s.n;
  bool stress = false;
  int field = 0;
  sph::for_each_field(p, [&](const auto& f, const auto& a) {
    using T = typename std::remove_reference_t<decltype(a)>::value_type;
    const bool here = present >> field++ & 1;
    if (static_cast<const void*>(&a) == static_cast<const void*>(&p.S)) stress = here;
    if (!f.snapshot || !here) return;
    if constexpr (std::is_same_v<T, sph::Vec<D>>) {
      std::vector<double> xyz(3 * n, 0.0);
      for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < D; ++k) xyz[3 * i + k] = a[i][k];
      s.vectors.emplace_back(f.snapshot, std::move(xyz));
    } else if constexpr (std::is_floating_point_v<T>) {
      s.scalars.emplace_back(f.snapshot, std::vector<double>(a.begin(), a.begin() + static_cast<long>(n)));
    } else if constexpr (std::is_integral_v<T>) {
      s.labels.emplace_back(f.snapshot, std::vector<std::int64_t>(a.begin(), a.begin() + static_cast<long>(n)));
    }
  });
  if (stress) {
    std::vector<double> s_eq(n);
    for (std::size_t a = 0; a < n; ++a) s_eq[a] = std::sqrt(3.0 * sph::second_invariant<D>(p.S[a]));
    s.scalars.emplace_back("von_mises_stress", std::move(s_eq));
  }
  return s;
}

template <int D>
SnapshotData snapshot_of(const sph::ParticleSet<D>& p, double t) {
  return snapshot_of(p, t, sph::field_bits(p));
}

}  // namespace ignis::io
