// Regularisation onto a uniform lattice (section 6.1.1's mode (b): back to the initial
// spacing every N steps): a new lattice of the given spacing over the material's extent,
// each site taking the material of the old particle whose cell (its volume m / rho as a
// cube) holds it, and the state moved across by the overlap of old and new cells
// (coupling/transfer.hpp: conservative, bounded). In a distributed run every rank places
// the same lattice (over the whole material's extent) and keeps the sites it owns, their
// state from its own particles and its halo's (the weights are the same on every rank that
// sees an old particle, as in coupling/adaptive.hpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "coupling/cell_owner.hpp"
#include "coupling/sharing.hpp"
#include "coupling/transfer.hpp"
#include "parallel/comm.hpp"
#include "particles/ghosts.hpp"
#include "particles/particle_set.hpp"

namespace ignis::coupling {

// The lattice sites of `spacing` over p's extent that lie in some old particle's cell, with
// that particle's material; h = h_over_dx spacing. Sites lie at (i + 1/2) spacing from the
// origin, as the scene's initial lattice does, so symmetry planes through 0 stay cell faces.
// Along a periodic axis the sites tile the period [lo, hi) exactly (its spacing the nearest
// one that does): cells of expanded particles reach past hi, and sites there would sit on
// the images of the first row (two particles at one point: a NaN at the next evaluation).
// The extent is over the first `own` particles on every rank of `comm` (all of p's, one
// process); a site's id is next_id plus its place in the lattice, the same on any number of
// ranks.
template <int D>
sph::ParticleSet<D> uniform_lattice_over(const sph::ParticleSet<D>& p, double spacing, double h_over_dx,
                                         const std::vector<typename sph::Boundaries<D>::Periodic>& periodic = {},
                                         const parallel::Comm& comm = {},
                                         std::size_t own = std::numeric_limits<std::size_t>::max()) {
  std::vector<double> low(D, std::numeric_limits<double>::infinity()), high(D, -std::numeric_limits<double>::infinity());
  for (std::size_t a = 0; a < std::min(own, p.n_real); ++a) {
    const double half = 0.5 * std::pow(p.m[a] / p.rho[a], 1.0 / D);
    for (int d = 0; d < D; ++d) {
      low[d] = std::min(low[d], p.x[a][d] - half);
      high[d] = std::max(high[d], p.x[a][d] + half);
    }
  }
  comm.min(low);
  comm.max(high);
  sph::Vec<D> lo, hi;
  for (int d = 0; d < D; ++d) lo[d] = low[d], hi[d] = high[d];
  // Sites at (i + 1/2) spacing from the origin: a symmetry plane through 0 is a cell face,
  // never a row of sites (a site on the plane sits on its own mirror image; the 2D half
  // domain of section 6.1.1 blew up from one at step 870).
  for (int d = 0; d < D; ++d) lo[d] = std::floor(lo[d] / spacing) * spacing;
  const CellOwner<D> owners(p);
  Eigen::Array<long, D, 1> count;
  sph::Vec<D> step = sph::Vec<D>::Constant(spacing);
  for (int d = 0; d < D; ++d)
    count[d] = std::max(1L, static_cast<long>(std::ceil((hi[d] - lo[d]) / spacing)));
  for (const auto& per : periodic) {
    const double period = per.hi - per.lo;
    count[per.axis] = std::max(1L, std::lround(period / spacing));
    step[per.axis] = period / static_cast<double>(count[per.axis]);
    lo[per.axis] = per.lo;
  }
  long total = 1;
  for (int d = 0; d < D; ++d) total *= count[d];
  sph::ParticleSet<D> q;
  q.next_id = p.next_id + static_cast<std::uint64_t>(total);
  if (p.n_real == 0) return q;  // a rank without particles (nor a halo) places none
  for (long s = 0; s < total; ++s) {
    sph::Vec<D> x;
    long rest = s;
    for (int d = 0; d < D; ++d) {
      x[d] = lo[d] + (static_cast<double>(rest % count[d]) + 0.5) * step[d];
      rest /= count[d];
    }
    const long owner = owners.owner(x);
    if (owner < 0) continue;
    const std::size_t j = q.size();
    q.resize_storage(j + 1);
    q.x[j] = x;
    q.h[j] = h_over_dx * spacing;
    q.material[j] = p.material[static_cast<std::size_t>(owner)];
    q.id[j] = p.next_id + static_cast<std::uint64_t>(s);
  }
  q.n_real = q.size();
  return q;
}

// p (real particles only) replaced by the regularised set; returns the transfer's report
// (over all ranks of `share`: collective).
template <int D>
TransferReport regularise_uniform(sph::ParticleSet<D>& p, double spacing, double h_over_dx,
                                  const std::vector<typename sph::Boundaries<D>::Periodic>& periodic = {},
                                  const Sharing<D>& share = {}) {
  p.drop_ghosts();
  const std::size_t own = p.n_real;
  if (share.fill_halo) {
    share.fill_halo();
    std::vector<std::uint32_t> all(p.n_real + p.n_halo);
    for (std::uint32_t a = 0; a < all.size(); ++a) all[a] = a;
    p = sph::subset(p, all);  // the halo's particles as old ones too
  }
  sph::ParticleSet<D> fresh = uniform_lattice_over(p, spacing, h_over_dx, periodic, share.comm, own);
  TransferReport r = transfer_by_overlap<D>(p, fresh, std::vector<double>(fresh.size(), spacing), own, true);
  keep_own_sites(share, p, own, fresh, r);
  p = std::move(fresh);
  return r;
}

}  // namespace ignis::coupling
