// Where the grid must be fine (issue 12's tags), from the particles binned by leaf: the shock
// band (particles with a compression indicator -h div v / c above a threshold), the lead
// band ahead of the shock (as deep as the shock travels until the next regularisation, plus
// a buffer: the refined material is still at rest when the shock reaches it, so refining it
// is exact), and the burn band (F_low < F < F_high). A leaf is refined only while its halves
// stay at least 2 h of its particles across, so one ring of leaves holds every neighbour. A
// leaf is coarsened only where all its material is quiet: fully burnt, or inert, expanding
// or at rest and below a pressure (the report's lesson: never remap inside the shock or the
// reaction zone).
#pragma once
#include <algorithm>
#include <limits>
#include <vector>

#include "grid/binning.hpp"
#include "grid/forest.hpp"
#include "particles/particle_set.hpp"

namespace ignis::coupling {

struct TagSettings {
  double shock_indicator = 0.05;  // -h div v / c above it: the shock band
  double lead = 0;                // mm ahead of the foremost shocked particle (along x)
  double F_low = 1e-4, F_high = 0.99;  // the burn band
  double quiet_pressure = 0.1;    // GPa: below it, and not compressed, inert material is quiet
};

// What the tags saw: the foremost shocked position (-inf: no shock) and the band counts.
struct TagReport {
  double shock_front = -std::numeric_limits<double>::infinity();
  std::size_t shocked = 0, burning = 0, refined = 0, coarsened = 0;
};

// Per leaf +1 (refine), -1 (coarsen) or 0, for Forest::adapt; `div_v` per real particle.
template <int D>
std::vector<int> leaf_tags(const grid::Forest<D>& f, const grid::Bins& bins, const sph::ParticleSet<D>& p,
                           const std::vector<double>& div_v, const TagSettings& s, TagReport* report = nullptr) {
  TagReport r;
  const bool burning = !p.F.empty();
  auto shocked = [&](std::size_t a) { return -p.h[a] * div_v[a] / p.c[a] > s.shock_indicator; };
  auto in_burn = [&](std::size_t a) { return burning && p.F[a] > s.F_low && p.F[a] < s.F_high; };
  auto quiet = [&](std::size_t a) {
    if (burning && p.F[a] >= s.F_high) return true;
    return (!burning || p.F[a] <= s.F_low) && p.P[a] < s.quiet_pressure && div_v[a] >= 0.0;
  };
  for (std::size_t a = 0; a < p.n_real; ++a)
    if (shocked(a)) {
      ++r.shocked;
      r.shock_front = std::max(r.shock_front, p.x[a][0]);
    }
  std::vector<int> tags(f.size(), 0);
  for (std::size_t k = 0; k < f.size(); ++k) {
    const auto& leaf = f.leaf(k);
    bool band = leaf.lo[0] <= r.shock_front + s.lead && leaf.lo[0] + leaf.size >= r.shock_front;
    bool all_quiet = true;
    double h_max = 0;
    for (std::uint32_t i = bins.start[k]; i < bins.start[k + 1]; ++i) {
      const std::size_t a = bins.order[i];
      h_max = std::max(h_max, p.h[a]);
      const bool burn = in_burn(a);
      r.burning += burn;
      band = band || burn || shocked(a);
      all_quiet = all_quiet && quiet(a);
    }
    if (band && leaf.level < f.max_level() && 0.5 * leaf.size >= 2.0 * h_max) {
      tags[k] = 1;
      ++r.refined;
    } else if (!band && all_quiet && leaf.level > f.min_level()) {
      tags[k] = -1;
      ++r.coarsened;
    }
  }
  if (report) *report = r;
  return tags;
}

}  // namespace ignis::coupling
