// A distributed run's share of a regularisation (coupling/adaptive.hpp, regularise.hpp):
// the ranks that take part, which new sites are this rank's (null: all of them, one
// process), and how the particle set takes its halo after its real particles (p.n_halo of
// them, no images), called on every rank when something is remapped.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "coupling/transfer.hpp"
#include "parallel/comm.hpp"
#include "particles/particle_set.hpp"

namespace ignis::coupling {

template <int D>
struct Sharing {
  parallel::Comm comm;
  std::function<bool(const sph::Vec<D>&)> owns;
  std::function<void()> fill_halo;
};

// After a transfer from `old` (this rank's own particles first, `own` of them, then its
// halo's) onto sites every rank placed alike: the sites this rank owns (the others keep
// theirs, with the same weights), and the report over the ranks, the kinetic energy to heat
// of its own old particles against its own new ones. Collective; one process keeps all.
template <int D>
void keep_own_sites(const Sharing<D>& share, const sph::ParticleSet<D>& old, std::size_t own,
                    sph::ParticleSet<D>& fresh, TransferReport& r) {
  if (!share.owns) return;
  std::vector<std::uint32_t> mine;
  for (std::size_t j = 0; j < fresh.n_real; ++j)
    if (share.owns(fresh.x[j])) mine.push_back(static_cast<std::uint32_t>(j));
  fresh = sph::subset(fresh, mine);
  double kinetic = 0;
  for (std::size_t a = 0; a < own; ++a) kinetic += 0.5 * old.m[a] * old.v[a].squaredNorm();
  for (std::size_t j = 0; j < fresh.n_real; ++j) kinetic -= 0.5 * fresh.m[j] * fresh.v[j].squaredNorm();
  r.kinetic_to_heat = share.comm.sum(kinetic);
  r.orphans = static_cast<std::size_t>(share.comm.sum(static_cast<long>(r.orphans)));
  r.dropped = 0;  // sites without mass are the superset's, not a rank's own
}

}  // namespace ignis::coupling
