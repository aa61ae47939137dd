// What one rank's step needs of the others in a distributed run: copies of their particles
// within reach of its own (the halo), appended as the first ghosts. A halo copy is its own
// origin (origin[k] = n_real + k, the identity image), so that the mirror and periodic
// images made after it, the neighbour search and every pair loop treat it as they treat a
// local particle; its state comes from its owner through this interface, never from a local
// particle. parallel/domain.hpp implements it over MPI; a serial run has none.
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

#include "particles/particle_set.hpp"

namespace ignis::sph {

template <int D>
struct Halo {
  virtual ~Halo() = default;
  // Appends the halo (every field as its owner has it) to a set without ghosts, and sets
  // p.n_halo. Collective.
  virtual void fill(ParticleSet<D>& p) = 0;
  // The same halo particles' state anew, after the owners changed it in place. Collective.
  virtual void refill(ParticleSet<D>& p) = 0;
  // Entries [n_real, n_real + n_halo) of one per-particle array (elements of `bytes` each)
  // from their owners' entries, for the halo of the last fill (previous = false) or of the
  // fill before it (previous = true: the step's start). Collective.
  virtual void refresh(std::byte* data, std::size_t bytes, bool previous) = 0;
  // The halo sizes of the last fill and of the one before.
  virtual std::size_t size(bool previous) const = 0;
};

// A halo copy's view of array a: a resized to n_real + halo and the halo entries renewed.
template <int D, class T>
void refresh_halo(Halo<D>* halo, std::vector<T>& a, std::size_t n_real, bool previous = false) {
  if (!halo) return;
  a.resize(std::max(a.size(), n_real + halo->size(previous)));
  halo->refresh(reinterpret_cast<std::byte*>(a.data()), sizeof(T), previous);
}

}  // namespace ignis::sph
