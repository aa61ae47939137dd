// A distributed run's share of a regularisation (coupling/adaptive.hpp, regularise.hpp):
// the ranks that take part, which new sites are this rank's (null: all of them, one
// process), and how the particle set takes its halo after its real particles (p.n_halo of
// them, no images), called on every rank when something is remapped.
#pragma once
#include <functional>

#include "parallel/comm.hpp"
#include "particles/particle_set.hpp"

namespace ignis::coupling {

template <int D>
struct Sharing {
  parallel::Comm comm;
  std::function<bool(const sph::Vec<D>&)> owns;
  std::function<void()> fill_halo;
};

}  // namespace ignis::coupling
