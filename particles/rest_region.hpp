// The region still at rest: particles the flyer's waves have not reached need no rates.
//
// A particle at rest among neighbours at rest, all in the pellet's initial state (P = 0,
// one e, alpha = alpha_min), has rates that are zero term by term: every pair term of
// rates.hpp carries P, v_ab, e_a - e_b or S, all zero. Its state then stays what it is, and
// so do its neighbours' rates. An evaluation therefore skips a particle when it was quiet
// at the last evaluation (at rest, every rate exactly zero) and no particle within reach of
// it was not, and the materials keep the P and c of every particle quiet at the last
// evaluation (its state is unchanged): the result is bitwise the one of the full computation
// (`RestRegion.SkippingChangesNothing`), and the cost falls with the fraction still at rest
// (most of the pellet for most of a run).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "particles/particle_set.hpp"

namespace ignis::sph {

template <int D>
struct RestRegion {
  bool enabled = true;
  std::vector<std::uint8_t> quiet;  // per real particle, at the last evaluation
  std::vector<std::uint8_t> skip;   // per real particle, for this evaluation
  std::vector<std::uint8_t> loud;   // per cell of the scratch grid
  std::size_t skipped = 0;          // in this evaluation
  double evaluated = 0, skipped_total = 0;  // particle-evaluations over the run

  // Nothing is known once the particles changed (a stage, a migration).
  void forget() { quiet.clear(); }
  // The same particles reordered (new particle i is old perm[i]): what was known of each
  // stays known.
  void follow(const std::vector<std::uint32_t>& perm) {
    if (quiet.size() != perm.size()) return forget();
    std::vector<std::uint8_t> moved(perm.size());
    for (std::size_t i = 0; i < perm.size(); ++i) moved[i] = quiet[perm[i]];
    quiet = std::move(moved);
  }
  // Some particles kept (new particle i < kept.size() is old kept[i]), others new after
  // them, n_real in all (a regularisation): the kept ones' state is unchanged, the new ones
  // are not known at rest.
  void keep(const std::vector<std::uint32_t>& kept, std::size_t n_real) {
    std::vector<std::uint8_t> now(n_real, 0);
    for (std::size_t i = 0; i < kept.size() && i < n_real; ++i) {
      if (kept[i] >= quiet.size()) return forget();
      now[i] = quiet[kept[i]];
    }
    quiet = std::move(now);
  }
  const std::uint8_t* mask() const { return enabled && skipped > 0 ? skip.data() : nullptr; }
  // The particles the last step left bit for bit as they were: quiet at the last
  // evaluation (v = 0 and every rate zero); nullptr when that is not known. Known whether or
  // not the rates of the region at rest are skipped (`enabled`): the materials need not
  // recompute the P and c of an unchanged state either way.
  const std::uint8_t* unchanged(std::size_t n_real) const {
    return quiet.size() == n_real ? quiet.data() : nullptr;
  }
  double skipped_fraction() const { return evaluated > 0 ? skipped_total / evaluated : 0.0; }
};

// Marks skip[a] for the real particles that are quiet and have no particle within `reach`
// (ghosts included, as their origins) that is not. A grid of cells at least `reach` wide:
// every particle within reach of a lies in a's cell or the next ones.
template <int D>
void find_skippable(const ParticleSet<D>& p, double reach, RestRegion<D>& r) {
  const std::size_t n = p.n_real, all = p.size();
  r.skip.assign(n, 0);
  r.skipped = 0;
  if (!r.enabled || r.quiet.size() != n || n == 0) return;
  // A halo particle (another rank's) is never known to be at rest, nor are its images.
  auto quiet = [&](std::size_t i) -> std::uint8_t {
    const std::size_t o = i < n ? i : p.origin[i - n];
    return o < n ? r.quiet[o] : 0;
  };
  Vec<D> lo = p.x[0], hi = p.x[0];
  for (std::size_t i = 0; i < all; ++i) {
    lo = lo.cwiseMin(p.x[i]);
    hi = hi.cwiseMax(p.x[i]);
  }
  double cell = reach;
  Eigen::Array<long, D, 1> dims;
  for (;;) {  // coarser where particles have flown far apart: no more cells than particles
    double cells = 1;
    for (int k = 0; k < D; ++k) {
      dims[k] = static_cast<long>(std::floor((hi[k] - lo[k]) / cell)) + 1;
      cells *= static_cast<double>(dims[k]);
    }
    if (cells <= 4.0 * static_cast<double>(all) + 64.0) break;
    cell *= 1.5;
  }
  auto coord = [&](const Vec<D>& x, int k) {
    return std::min(static_cast<long>((x[k] - lo[k]) / cell), dims[k] - 1);
  };
  auto index = [&](const Eigen::Array<long, D, 1>& c) {
    long i = 0;
    for (int k = D - 1; k >= 0; --k) i = i * dims[k] + c[k];
    return static_cast<std::size_t>(i);
  };
  long cells = 1;
  for (int k = 0; k < D; ++k) cells *= dims[k];
  r.loud.assign(static_cast<std::size_t>(cells), 0);
  for (std::size_t i = 0; i < all; ++i) {
    if (quiet(i)) continue;
    Eigen::Array<long, D, 1> c;
    for (int k = 0; k < D; ++k) c[k] = coord(p.x[i], k);
    r.loud[index(c)] = 1;
  }
  std::size_t skipped = 0;
#pragma omp parallel for schedule(static) reduction(+ : skipped)
  for (std::size_t a = 0; a < n; ++a) {
    if (!r.quiet[a]) continue;
    Eigen::Array<long, D, 1> c0, c;
    for (int k = 0; k < D; ++k) c0[k] = coord(p.x[a], k);
    bool loud = false;
    // The 3^D block around a's cell.
    for (int m = 0; m < (D == 1 ? 3 : D == 2 ? 9 : 27) && !loud; ++m) {
      int rest = m;
      bool inside = true;
      for (int k = 0; k < D; ++k) {
        c[k] = c0[k] + (rest % 3) - 1;
        rest /= 3;
        inside = inside && c[k] >= 0 && c[k] < dims[k];
      }
      loud = inside && r.loud[index(c)];
    }
    r.skip[a] = !loud;
    skipped += !loud;
  }
  r.skipped = skipped;
}

// After an evaluation: which real particles are at rest with every rate exactly zero.
template <int D>
void record_quiet(const ParticleSet<D>& p, const Rates<D>& rates, const std::vector<double>& dalpha,
                  const std::vector<double>& dlambda, RestRegion<D>& r) {
  const std::size_t n = p.n_real;
  r.evaluated += static_cast<double>(n);
  r.skipped_total += static_cast<double>(r.skipped);
  r.quiet.resize(n);
  const bool strength = !rates.dS.empty();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    const Vec<D> zero = Vec<D>::Zero();
    r.quiet[a] = p.v[a] == zero && rates.dv[a] == zero && rates.dx[a] == zero &&
                 rates.dlnrho[a] == 0.0 && rates.de[a] == 0.0 && rates.de_conduction[a] == 0.0 &&
                 rates.lap_e[a] == 0.0 &&
                 dalpha[a] == 0.0 && dlambda[a] == 0.0 &&
                 (!strength || rates.dS[a] == Tensor<D>::Zero());
  }
}

}  // namespace ignis::sph
