// A particle set's real positions as the grid's points (grid/ knows points, not particles).
#pragma once
#include <array>
#include <vector>

#include "particles/particle_set.hpp"

namespace ignis::coupling {

template <int D>
std::vector<std::array<double, D>> points_of(const sph::ParticleSet<D>& p) {
  std::vector<std::array<double, D>> x(p.n_real);
  for (std::size_t a = 0; a < p.n_real; ++a)
    for (int k = 0; k < D; ++k) x[a][k] = p.x[a][k];
  return x;
}

}  // namespace ignis::coupling
