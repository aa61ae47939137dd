// Adaptive resolution through the grid (issue 12, section 6.1.1's modes c, d and e): a
// forest over the particles whose leaves are fine in the bands and coarse elsewhere, and a
// new particle set in the leaves whose resolution changes, the state moved across by the
// overlap transfer (coupling/transfer.hpp: mass, momentum, total energy and m F conserved to
// round-off, F and stress bounded).
//
// A leaf of level l holds particles of spacing s_l = s_fine 2^(levels - l), per_leaf of them
// per side, so a leaf is never smaller than 2 h of its particles. The finest leaves' faces lie
// on the scene's initial lattice (sites at (i + 1/2) s_fine from the origin), and so do every
// coarser level's: refining or coarsening material still in its initial state is exact.
//
// Each particle is
// - pristine: still in its material's initial state, to 1e-9 (rho and e; nothing but SPH's
//   exponentially small precursor has reached it, so remapping it is exact to that);
// - quiet: fully burnt (where coarsen_burnt is set), pristine and at rest, or (where a quiet
//   pressure is set) explosive not fully burnt, below that pressure in magnitude and not
//   compressing: released. Released explosive does not ignite (ignition needs rho / rho0 >
//   1 + a, far above such a pressure) and grows at most G1 P^y (0.37 /us at 1 GPa for
//   HNS-IV). The flyer is never released: a thin body coarsened to leaves as deep as itself
//   leaves their lattices no site inside it. Burnt products are disturbed unless
//   coarsen_burnt is set (coarsened behind a 1D detonation they carry the Taylor wave's
//   pressure within a few percent, not to standard SPH's 0.3 %: bench/RESULTS.md);
// - a seed otherwise (shocked, burning, compressed, or a pristine body in motion: a flyer
//   about to strike). The seeds are the union of the shock band (where a shock indicator is
//   set, only where -h div v / c exceeds it), the burn band (burning, F_low < F < F_high; or,
//   where a burn gradient is set, only where |grad F| h exceeds it: the front) and the
//   pristine bodies in motion;
// - disturbed where the indicators leave it out: neither a seed nor quiet (it does not draw
//   the band, and mode e does not remap it).
// The band is every point within reach of a seed (its kernel's and its coarser neighbour's),
// and every leaf of pristine material within the seed's lead: as deep as a shock travels
// until the next regularisation plus a buffer, so the material the shock will reach is
// refined while it is still pristine (SeedBand). Band leaves are refined to the finest level;
// the others are coarsened where they hold only quiet material (2:1 balanced in between).
//
// Which leaves are remapped: all of them (section 6.1.1's mode d, the report's
// regularisation), or (ignis's mode e) only those whose particles' spacing differs from the
// leaf's where every particle may go the leaf's way: refined only if pristine (exact),
// coarsened only if pristine or quiet. Pristine material goes onto the leaf's lattice (it is
// at rest on the scene's lattice, so the remap is exact); quiet material, which moves, is
// merged by the cells of its initial positions (merged_by_initial_cell), one process only.
// No shocked or burning particle is ever remapped onto a lattice, and quiet material is
// never refined while it is quiet (a released Kapton flyer coarsened and refined as waves
// crossed it grew a tensile instability at the seam, 1D, 200 um at 1.5 km/s; the flyer is
// never released now). What a wave reached while coarse is split to its leaf's level
// (split_by_cube): the one refinement of moving material, each child its parent's state.
//
// In a distributed run (Sharing) every rank builds the same forest over the whole scene (the
// extents and each pass's tags reduced over the ranks), agrees per leaf on what to remap (its
// particles' counts and kinds reduced), and makes the new sites it owns from its own old
// particles and those of its halo that are remapped: an old particle's weights are the same
// on every rank that sees it (the same sites around it), so each rank's sites take exactly
// their shares, and mass, momentum, energy and m F are conserved over the ranks.
#pragma once
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "coupling/cell_owner.hpp"
#include "coupling/points.hpp"
#include "coupling/sharing.hpp"
#include "coupling/transfer.hpp"
#include "grid/binning.hpp"
#include "grid/forest.hpp"
#include "parallel/comm.hpp"
#include "particles/kernel.hpp"
#include "particles/neighbours.hpp"
#include "particles/particle_set.hpp"

namespace ignis::coupling {

struct AdaptSettings {
  double fine_spacing = 0;  // mm: the finest particle spacing
  int levels = 3;           // the coarsest spacing is fine_spacing 2^levels
  int per_leaf = 4;         // particles per leaf side (a leaf spans at least 2 h)
  double h_over_dx = 2;
  double lead = 0;          // mm: the band's reach around the seeds
  double F_low = 1e-4, F_high = 0.99;  // burning between them; fully burnt above F_high
  double quiet_pressure = 0;           // GPa: released explosive is below it in magnitude (0: none is)
  int explosive = -1;                  // the material that may be released (-1: none)
  double shock_indicator = 0;          // -h div v / c above it: the shock band (0: every disturbed particle seeds)
  double burn_gradient = 0;            // |grad F| h above it: the burn band (0: F_low < F < F_high)
  double lead_factor = 1.5;            // the band: this times the seeds' travel to the next regularisation
  bool coarsen_burnt = false;          // fully burnt products are quiet (else disturbed)
  bool remap_all = false;              // mode d; mode e when false
  // Relative to the initial density and (1 + |e0|) for e; km/s for v: within it a particle is
  // still in its material's initial state.
  double pristine_tolerance = 1e-9;
  double spacing(int level) const { return fine_spacing * std::ldexp(1.0, levels - level); }
  double tree_size() const { return per_leaf * spacing(0); }
};

// Each material's initial state (density, specific energy), from the scene at t = 0.
struct PristineState {
  std::vector<double> rho, e;
};

// Over the ranks of `comm`: a rank may hold none of a material.
template <int D>
PristineState pristine_state_of(const sph::ParticleSet<D>& p, const parallel::Comm& comm = {}) {
  PristineState s;
  constexpr double none = -std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < p.n_real; ++a) {
    const auto k = static_cast<std::size_t>(p.material[a]);
    if (k >= s.rho.size()) {
      s.rho.resize(k + 1, none);
      s.e.resize(k + 1, none);
    }
    if (s.rho[k] == none) {
      s.rho[k] = p.rho[a];
      s.e[k] = p.e[a];
    }
  }
  const auto materials = static_cast<std::size_t>(comm.max(static_cast<long>(s.rho.size())));
  s.rho.resize(materials, none);
  s.e.resize(materials, none);
  comm.max(s.rho);
  comm.max(s.e);
  for (std::size_t k = 0; k < materials; ++k)
    if (s.rho[k] == none) s.rho[k] = -1.0, s.e[k] = 0.0;  // no particle of it anywhere
  return s;
}


enum class Kind : std::uint8_t { seed, pristine_moving, pristine_at_rest, quiet, disturbed };

// The kinds that draw the band (a pristine body in motion is about to strike), and those
// still in their initial state.
inline bool draws_band(Kind k) { return k == Kind::seed || k == Kind::pristine_moving; }
inline bool is_pristine(Kind k) { return k == Kind::pristine_at_rest || k == Kind::pristine_moving; }

template <int D>
struct Classified {
  std::vector<Kind> kind;
  std::vector<int> level;  // the level of each particle's own spacing (m / rho0)^(1/D)
  std::size_t seeds = 0;
};

// |grad F| h of each real particle: the SPH gradient sum_b V_b (F_b - F_a) grad_a W_ab over
// the last evaluation's lists (none yet, or no F: all zero).
template <int D>
std::vector<double> burn_steepness(const sph::ParticleSet<D>& p, const sph::NeighbourList& nl) {
  std::vector<double> g(p.n_real, 0.0);
  if (p.F.empty() || nl.particles() != p.n_real) return g;
  using K = sph::Wendland<D>;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    sph::Vec<D> grad = sph::Vec<D>::Zero();
    for (std::uint32_t k = nl.offset[a]; k < nl.offset[a + 1]; ++k) {
      const std::uint32_t b = nl.index[k];
      const sph::Vec<D> r = p.x[a] - p.x[b];
      grad += p.m[b] / p.rho[b] * (p.F[b] - p.F[a]) * K::gradient_factor(r.norm(), 0.5 * (p.h[a] + p.h[b])) * r;
    }
    g[a] = grad.norm() * p.h[a];
  }
  return g;
}

// `steepness`: burn_steepness, where the settings set a burn gradient.
template <int D>
Classified<D> classify(const sph::ParticleSet<D>& p, const PristineState& ps, const AdaptSettings& s,
                       const std::vector<double>& steepness = {}) {
  if (s.burn_gradient > 0 && steepness.size() != p.n_real)
    throw std::invalid_argument("coupling::classify: a burn gradient needs the burn's steepness of every particle");
  Classified<D> c;
  c.kind.resize(p.n_real);
  c.level.resize(p.n_real);
  const bool burning = !p.F.empty();
  const double tol = s.pristine_tolerance;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    const auto k = static_cast<std::size_t>(p.material[a]);
    // SPH's numerical precursor runs ahead of the shock by 2 h per step, exponentially small
    // (a velocity of 1e-66 km/s): that much is still the initial state.
    const bool pristine = std::abs(p.rho[a] - ps.rho[k]) <= tol * ps.rho[k] &&
                          std::abs(p.e[a] - ps.e[k]) <= tol * (1.0 + std::abs(ps.e[k]));
    const bool at_rest = p.v[a].squaredNorm() <= tol * tol;
    const bool burnt = burning && p.F[a] >= s.F_high;
    const bool inert = !burning || p.F[a] <= s.F_low;
    const bool released = p.material[a] == s.explosive && !burnt && std::abs(p.P[a]) < s.quiet_pressure &&
                          p.div_v[a] >= 0.0;
    const bool quiet = (burnt && s.coarsen_burnt) || released;
    const bool shock_band =
        s.shock_indicator > 0 ? -p.h[a] * p.div_v[a] > s.shock_indicator * p.c[a] : !quiet && !burnt;
    const bool burn_band = s.burn_gradient > 0 ? steepness[a] > s.burn_gradient : !inert && !burnt && !quiet;
    if (pristine) c.kind[a] = at_rest ? Kind::pristine_at_rest : Kind::pristine_moving;
    else if (shock_band || burn_band) c.kind[a] = Kind::seed;
    else c.kind[a] = quiet ? Kind::quiet : Kind::disturbed;
    c.seeds += draws_band(c.kind[a]);
    // By mass: a merger of quiet material is exactly 2^D of the finer level's masses. (A
    // lattice's masses are rho s^D: products put on one at rho != rho0 read as another level
    // at every regularisation and were remapped again and again, until a state went
    // unphysical; bench/RESULTS.md, "Burnt products left alone".)
    const double own = std::pow(p.m[a] / ps.rho[k], 1.0 / D);
    c.level[a] = std::clamp(static_cast<int>(std::lround(std::log2(s.spacing(0) / own))), 0, s.levels);
  }
  return c;
}

// Whether a leaf belongs to the band: within `reach` of some seed point, or within that seed's
// lead where the leaf holds pristine material. The lead is for what the shock will run into
// before the next regularisation, and only pristine material lies ahead of it; toward
// released or burnt material behind, the band needs only the kernels' reach. A seed's lead is
// either one distance for all (the same all round), or `travel` times
// its own signal speed (c + |v|), plus a margin: a shock runs slower than the sound behind it
// (c + u_p behind > U_s), so the shocked seeds a few h behind its foot lead it, and a front
// decayed far from the impact draws a shorter lead than the hot impact face. Each seed's ball
// is its own, so the band is the same over any number of ranks. Seeds are hashed by cells of
// the longest lead, pristine points by cells of the reach.
template <int D>
class SeedBand {
 public:
  // One distance all round.
  SeedBand(const sph::ParticleSet<D>& p, const Classified<D>& c, double lead) : p_(p), lead_(lead), reach_(lead) {
    hash(c);
  }

  // A seed's lead is travel * its signal (c + |v|) + `margin`; `fastest`: the largest signal
  // of any seed (on any rank: the cells are then the same everywhere).
  SeedBand(const sph::ParticleSet<D>& p, const Classified<D>& c, const std::vector<double>& signal, double travel,
           double margin, double reach, double fastest)
      : p_(p), lead_(std::max(travel * fastest + margin, reach)), reach_(reach) {
    hash(c);
    own_lead_.assign(p.n_real, lead_);
    for (std::size_t a = 0; a < p.n_real; ++a)
      if (draws_band(c.kind[a])) own_lead_[a] = std::min(lead_, travel * signal[a] + margin);
  }

  // What this rank's particles say of a leaf: {a seed within its reach, a seed within its
  // lead, pristine material inside}. Over several ranks each part is reduced on its own
  // before `in_band` combines them: the seed and the pristine material beside it may lie on
  // different ranks.
  using Parts = std::array<bool, 3>;
  Parts parts(const grid::Leaf<D>& leaf) const {
    const bool reach = any_within(seeds_, leaf, reach_, [this](std::uint32_t) { return reach_; });
    if (reach || reach_ >= lead_) return {reach, reach, false};
    const bool pristine = any_within(pristine_, leaf, 0.0, [](std::uint32_t) { return 0.0; });
    const bool lead =
        any_within(seeds_, leaf, lead_, [this](std::uint32_t a) { return own_lead_.empty() ? lead_ : own_lead_[a]; });
    return {false, lead, pristine};
  }
  static bool in_band(const Parts& q) { return q[0] || (q[1] && q[2]); }

  // The leaf's band flag from this rank's particles alone (one rank: the band).
  bool near(const grid::Leaf<D>& leaf) const { return in_band(parts(leaf)); }

  double lead() const { return lead_; }

 private:
  using Index = Eigen::Array<long, D, 1>;
  struct Cells {
    double size;
    std::unordered_map<long, std::vector<std::uint32_t>> cells;
  };

  void hash(const Classified<D>& c) {
    for (std::size_t a = 0; a < p_.n_real; ++a) {
      const Kind k = c.kind[a];
      if (draws_band(k)) seeds_.cells[key(cell_of(p_.x[a], lead_))].push_back(static_cast<std::uint32_t>(a));
      if (reach_ < lead_ && is_pristine(k))
        pristine_.cells[key(cell_of(p_.x[a], reach_))].push_back(static_cast<std::uint32_t>(a));
    }
  }

  // Calls f on every cell index from lo to hi (inclusive) until it returns true.
  template <class Fn>
  static bool for_each_cell(const Index& lo, const Index& hi, Fn&& f) {
    Index c = lo;
    for (;;) {
      if (f(c)) return true;
      int d = 0;
      for (; d < D; ++d) {
        if (++c[d] <= hi[d]) break;
        c[d] = lo[d];
      }
      if (d == D) return false;
    }
  }

  // Whether a point a of `cells` lies within dist(a) of the leaf's box (0: inside it);
  // `reach` bounds every dist(a) and is at most the cells' size.
  template <class Dist>
  bool any_within(const Cells& cells, const grid::Leaf<D>& leaf, double reach, Dist&& dist) const {
    Index lo, hi;
    for (int d = 0; d < D; ++d) {
      lo[d] = static_cast<long>(std::floor((leaf.lo[d] - reach) / cells.size));
      hi[d] = static_cast<long>(std::floor((leaf.lo[d] + leaf.size + reach) / cells.size));
    }
    return for_each_cell(lo, hi, [&](const Index& k) {
      const auto it = cells.cells.find(key(k));
      if (it == cells.cells.end()) return false;
      for (std::uint32_t a : it->second) {
        double gap2 = 0;
        bool inside = true;
        for (int d = 0; d < D; ++d) {
          const double below = leaf.lo[d] - p_.x[a][d], above = p_.x[a][d] - leaf.lo[d] - leaf.size;
          inside = inside && below <= 0.0 && above < 0.0;
          const double g = std::max({0.0, below, above});
          gap2 += g * g;
        }
        const double r = dist(a);
        if (r > 0 ? gap2 < r * r : inside) return true;
      }
      return false;
    });
  }

  static Index cell_of(const sph::Vec<D>& x, double size) {
    Index c;
    for (int d = 0; d < D; ++d) c[d] = static_cast<long>(std::floor(x[d] / size));
    return c;
  }
  static long key(const Index& c) {
    long k = 0;
    for (int d = 0; d < D; ++d) k = k * 1000003 + c[d];
    return k;
  }
  const sph::ParticleSet<D>& p_;
  double lead_ = 0, reach_ = 0;
  Cells seeds_{lead_, {}}, pristine_{reach_, {}};
  std::vector<double> own_lead_;  // per particle (seeds only); empty: lead_ for every seed
};

// 1 for each leaf of f in the band (leaves at `below_level` and finer are not asked: 0),
// from the parts of every rank of `comm`.
template <int D, std::size_t N>
std::vector<int> band_flags(const grid::Forest<D>& f, const std::function<std::array<bool, N>(const grid::Leaf<D>&)>& parts,
                            const std::function<bool(const std::array<bool, N>&)>& in_band, const parallel::Comm& comm,
                            int below_level = std::numeric_limits<int>::max()) {
  std::vector<double> said(N * f.size(), 0.0);
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (f.leaf(k).level >= below_level) continue;
    const std::array<bool, N> q = parts(f.leaf(k));
    for (std::size_t j = 0; j < N; ++j) said[N * k + j] = q[j] ? 1.0 : 0.0;
  }
  comm.max(said);
  std::vector<int> flags(f.size(), 0);
  for (std::size_t k = 0; k < f.size(); ++k) {
    std::array<bool, N> q;
    for (std::size_t j = 0; j < N; ++j) q[j] = said[N * k + j] > 0;
    flags[k] = f.leaf(k).level < below_level && in_band(q) ? 1 : 0;
  }
  return flags;
}

// A forest over p's real particles (whole trees of the coarsest leaf side, aligned on the
// origin), its leaves refined to the finest level wherever `in_band` says so of the parts
// that `parts` gives of a leaf on each rank of `comm`, each part reduced (or) over the ranks
// first (the same forest on each).
template <int D, std::size_t N>
grid::Forest<D> forest_over(const sph::ParticleSet<D>& p, const AdaptSettings& s,
                            const std::function<std::array<bool, N>(const grid::Leaf<D>&)>& parts,
                            const std::function<bool(const std::array<bool, N>&)>& in_band,
                            const parallel::Comm& comm = {}) {
  const double tree = s.tree_size();
  std::vector<double> low(D, std::numeric_limits<double>::infinity()), high(D, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < p.n_real; ++i)
    for (int d = 0; d < D; ++d) {
      low[d] = std::min(low[d], p.x[i][d]);
      high[d] = std::max(high[d], p.x[i][d]);
    }
  comm.min(low);
  comm.max(high);
  std::array<double, D> lo;
  std::array<int, D> trees;
  for (int d = 0; d < D; ++d) {
    lo[d] = std::floor(low[d] / tree) * tree;
    trees[d] = static_cast<int>(std::floor((high[d] - lo[d]) / tree)) + 1;
  }
  grid::Forest<D> f(lo, tree, trees, 0, s.levels);
  for (int pass = 0; pass < s.levels; ++pass) {
    const std::vector<int> tags = band_flags<D, N>(f, parts, in_band, comm, s.levels);
    if (std::find(tags.begin(), tags.end(), 1) == tags.end()) break;
    f.adapt(tags);
  }
  return f;
}

// The Morton frame whose curve is the forest's (sph::CurveFrame): the brick's corner, cells
// of its finest level, and bits for the trees' positions above them; p4est numbers a
// brick's trees along the Morton curve of their positions, x fastest, as it numbers a
// tree's quadrants (tested: CurveTest.TheForestsLeavesAreInItsFramesCurveOrder). Keys
// hold 63 bits in 1D, 31 and 21 per axis in 2D and 3D: a deeper forest's finest cells share
// keys, and its finest leaves are ordered by the frame's coarser cells.
template <int D>
sph::CurveFrame<D> curve_frame_of(const grid::Forest<D>& f) {
  int tree_bits = 0;
  for (int n : f.trees())
    while ((1 << tree_bits) < n) ++tree_bits;
  constexpr int most = D == 1 ? 63 : (D == 2 ? 31 : 21);
  const int level = std::min(f.max_level(), most - tree_bits);
  sph::CurveFrame<D> frame;
  for (int k = 0; k < D; ++k) frame.lo[k] = f.lo()[k];
  frame.inv_cell = std::ldexp(1.0, level) / f.tree_size();
  frame.bits = tree_bits + level;
  return frame;
}

// One part per leaf: a plain band predicate.
template <int D>
grid::Forest<D> forest_over(const sph::ParticleSet<D>& p, const AdaptSettings& s,
                            const std::function<bool(const grid::Leaf<D>&)>& in_band,
                            const parallel::Comm& comm = {}) {
  return forest_over<D, 1>(
      p, s, [&in_band](const grid::Leaf<D>& l) { return std::array<bool, 1>{in_band(l)}; },
      [](const std::array<bool, 1>& q) { return q[0]; }, comm);
}

struct AdaptReport {
  TransferReport transfer;
  std::size_t leaves = 0, remapped_leaves = 0;
  std::size_t before = 0, after = 0, remapped = 0, created = 0;
  std::size_t stranded = 0;  // non-pristine particles in leaves finer than themselves
  std::size_t split = 0;     // of those, the disturbed and seeds, split to their leaf's level (split_by_cube)
  bool changed() const { return remapped > 0 || split > 0; }
  std::size_t filled = 0;    // empty leaves remapped because a remapped particle's cell reaches them
  // This rank's particles left as they were: new particle i < kept.size() is old kept[i];
  // the created ones follow them.
  std::vector<std::uint32_t> kept;
};

// Quiet material in motion coarsened by merging: the old particles of each leaf whose
// initial positions x0 fall in one cell of the leaf's lattice (spacing `step[i]` for old
// particle i) become one particle, at their centre of mass, with their summed mass,
// momentum, energy, m F and volume (apply_weights with weights 1). Their cells tile the
// space they fill, so the merged one's volume is that space's: a lattice laid over moving
// material instead is out of register with the kept particles beside it (its sites at the
// leaf's box, theirs where the flow took them), and the sites at the seam took their
// neighbours' space as well as their own (1D: masses 1.5 times the others', the Taylor wave
// behind a detonation carried a pressure noise of 18-28 % rms). x0 is a Lagrangian coordinate
// (the lattice's sites for the material the scene placed or a pristine remap refined; the
// centroid of the members' for a merged particle), so a complete cell's members are exactly
// 2^D of the finer level's and the merged mass is the coarser level's.
template <int D>
sph::ParticleSet<D> merged_by_initial_cell(const sph::ParticleSet<D>& old, const std::vector<std::uint32_t>& leaf_of,
                                           const std::vector<double>& step, double h_over_dx,
                                           std::uint64_t& numbered, TransferReport& report) {
  std::map<std::array<long, D + 2>, std::uint32_t> group;
  std::vector<Weight> pairs;
  sph::ParticleSet<D> fresh;
  std::vector<sph::Vec<D>> centre;
  std::vector<double> mass;
  for (std::uint32_t a = 0; a < old.n_real; ++a) {
    std::array<long, D + 2> key;
    key[0] = leaf_of[a];
    key[1] = old.material[a];
    for (int d = 0; d < D; ++d) key[2 + d] = static_cast<long>(std::floor(old.x0[a][d] / step[a]));
    auto [it, added] = group.try_emplace(key, static_cast<std::uint32_t>(centre.size()));
    if (added) {
      centre.push_back(sph::Vec<D>::Zero());
      mass.push_back(0.0);
      const std::size_t j = fresh.size();
      fresh.resize_storage(j + 1);
      fresh.h[j] = h_over_dx * step[a];
      fresh.material[j] = old.material[a];
      fresh.id[j] = numbered++;
    }
    centre[it->second] += old.m[a] * old.x[a];
    mass[it->second] += old.m[a];
    pairs.push_back({a, static_cast<std::int64_t>(it->second), 1.0});
  }
  for (std::size_t j = 0; j < fresh.size(); ++j) fresh.x[j] = centre[j] / mass[j];
  fresh.n_real = fresh.size();
  prepare_new_set(old, fresh);
  apply_weights<D>(old, fresh, pairs, report, true);
  return fresh;
}

// The deformation gradient dx/dx0 about particle a: the least-squares fit of its
// neighbours' (same material; real, halo and images, as the lists index them) offsets
// x_b - x_a to their initial ones x0_b - x0_a, scaled
// so that its determinant is a's own volume over its initial one (`volume_ratio`). Where
// there is nothing to fit (1D, no neighbour lists, too few neighbours) or the fit folds
// (det <= 0), the isotropic volume_ratio^(1/D) I.
template <int D>
sph::Tensor<D> deformation_of(const sph::ParticleSet<D>& p, std::size_t a, const sph::NeighbourList* nl,
                              double volume_ratio) {
  const sph::Tensor<D> isotropic = std::pow(volume_ratio, 1.0 / D) * sph::Tensor<D>::Identity();
  if (D == 1 || !nl || nl->particles() != p.n_real) return isotropic;
  sph::Tensor<D> A = sph::Tensor<D>::Zero(), B = sph::Tensor<D>::Zero();
  int count = 0;
  for (std::uint32_t k = nl->offset[a]; k < nl->offset[a + 1]; ++k) {
    const std::uint32_t b = nl->index[k];
    if (b >= p.size() || p.material[b] != p.material[a]) continue;
    const sph::Vec<D> d0 = p.x0[b] - p.x0[a], d = p.x[b] - p.x[a];
    A += d0 * d0.transpose();
    B += d * d0.transpose();
    ++count;
  }
  if (count < 2 * D) return isotropic;
  const double scale = std::pow(A.trace() / D, D);
  if (!(A.determinant() > 1e-6 * scale)) return isotropic;
  const sph::Tensor<D> fit = B * A.inverse();
  const double det = fit.determinant();
  if (!(det > 0)) return isotropic;
  return std::pow(volume_ratio / det, 1.0 / D) * fit;
}

// Disturbed material coarser than its leaf (a wave reached it before the band did) split to
// the leaf's level; quiet material is left as it is until a wave reaches it (split in
// the band and merged again outside it at each regularisation, coarsened products at a free
// face churned to c^2 < 0, 1D). It may not go onto the leaf's lattice, which is exact only
// at rest. Old particle i becomes per_side[i]^D children on the lattice of its initial cube
// (side initial_side[i], the spacing of its level), carried to where the flow took it by
// its deformation J[i] (deformation_of): child x = x_i + J[i] d0 and x0 = x0_i + d0 for the
// lattice's offsets d0, so a later merge by initial cell finds them on the initial lattice.
// Each takes an equal share through apply_weights (mass, momentum, energy and m F to
// round-off; the parent's v, rho, e, F and S) and h / per_side[i]. What the parent left
// unresolved stays so, but the waves that come next meet particles of the leaf's spacing.
// Old particle i's children are numbered from first_id[i] on.
template <int D>
sph::ParticleSet<D> split_by_cube(const sph::ParticleSet<D>& old, const std::vector<int>& per_side,
                                  const std::vector<double>& initial_side, const std::vector<sph::Tensor<D>>& J,
                                  const std::vector<std::uint64_t>& first_id, TransferReport& report) {
  sph::ParticleSet<D> fresh;
  std::vector<Weight> pairs;
  std::vector<sph::Vec<D>> offset;
  for (std::uint32_t a = 0; a < old.n_real; ++a) {
    const int n = per_side[a];
    long children = 1;
    for (int d = 0; d < D; ++d) children *= n;
    for (long q = 0; q < children; ++q) {
      const std::size_t j = fresh.size();
      fresh.resize_storage(j + 1);
      sph::Vec<D> d0;
      for (long d = 0, rest = q; d < D; ++d, rest /= n)
        d0[d] = ((static_cast<double>(rest % n) + 0.5) / n - 0.5) * initial_side[a];
      fresh.x[j] = old.x[a] + J[a] * d0;
      offset.push_back(d0);
      fresh.h[j] = old.h[a] / n;
      fresh.material[j] = old.material[a];
      fresh.id[j] = first_id[a] + static_cast<std::uint64_t>(q);
      pairs.push_back({a, static_cast<std::int64_t>(j), 1.0 / static_cast<double>(children)});
    }
  }
  fresh.n_real = fresh.size();
  prepare_new_set(old, fresh);
  apply_weights<D>(old, fresh, pairs, report, true);
  for (const auto& w : pairs) fresh.x0[static_cast<std::size_t>(w.to)] = old.x0[w.from] + offset[static_cast<std::size_t>(w.to)];
  return fresh;
}

// The first id of each of this rank's parents' children (count[i] of parent id[i]), from
// `numbered` on, in the order of the parents' ids over all ranks: the same on any number of
// ranks, as the lattice sites' are (numbering in rank order gave a distributed run other ids
// than the serial one). Collective; `numbered` ends past every rank's children.
inline std::vector<std::uint64_t> numbered_by_parent(const parallel::Comm& comm, const std::vector<std::uint64_t>& id,
                                                     const std::vector<std::uint64_t>& count, std::uint64_t& numbered) {
  std::vector<double> per_rank(static_cast<std::size_t>(comm.size()), 0.0);
  per_rank[static_cast<std::size_t>(comm.rank())] = static_cast<double>(id.size());
  comm.sum(per_rank);
  std::size_t offset = 0, total = 0;
  for (int q = 0; q < comm.size(); ++q) {
    if (q < comm.rank()) offset += static_cast<std::size_t>(per_rank[static_cast<std::size_t>(q)]);
    total += static_cast<std::size_t>(per_rank[static_cast<std::size_t>(q)]);
  }
  std::vector<double> all(2 * total, 0.0);  // every rank's parents' ids, then their counts
  for (std::size_t i = 0; i < id.size(); ++i) {
    all[offset + i] = static_cast<double>(id[i]);
    all[total + offset + i] = static_cast<double>(count[i]);
  }
  comm.sum(all);
  std::vector<std::size_t> by_id(total);
  std::iota(by_id.begin(), by_id.end(), std::size_t{0});
  std::sort(by_id.begin(), by_id.end(), [&all](std::size_t a, std::size_t b) { return all[a] < all[b]; });
  std::vector<std::uint64_t> first(total);
  for (std::size_t j : by_id) {
    first[j] = numbered;
    numbered += static_cast<std::uint64_t>(all[total + j]);
  }
  return std::vector<std::uint64_t>(first.begin() + static_cast<long>(offset),
                                    first.begin() + static_cast<long>(offset + id.size()));
}

// p's real particles re-zoned on the forest (the rules at the top of this file), the new
// particles of leaf k `spacing[k]` apart (empty: the leaf's level's spacing); shocked,
// burning or disturbed particles coarser than their leaf split (split_by_cube, shaped by the
// last evaluation's `neighbours` where given). Where anything was remapped or split the
// ghosts are dropped and the caller re-evaluates (AdaptReport::changed); otherwise p is
// unchanged.
// The report's figures are over all ranks of `share` (collective).
template <int D>
AdaptReport regularise_on(const grid::Forest<D>& f, sph::ParticleSet<D>& p, const Classified<D>& c,
                          const AdaptSettings& s, const std::vector<double>& spacing = {},
                          const Sharing<D>& share = {}, const sph::NeighbourList* neighbours = nullptr) {
  const parallel::Comm& comm = share.comm;
  AdaptReport r;
  r.before = static_cast<std::size_t>(comm.sum(static_cast<long>(p.n_real)));
  r.leaves = f.size();
  const grid::Bins bins = grid::bin_points<D>(f, points_of(p));
  // Per leaf, over the ranks: how many particles, whether one's spacing is not the leaf's,
  // whether all may go the leaf's way (pristine or quiet; mode d: always).
  std::vector<double> count(f.size()), mismatch(f.size(), 0.0), allowed(f.size(), 1.0);
  long stranded = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const int level = f.leaf(k).level;
    count[k] = static_cast<double>(bins.count(k));
    for (std::uint32_t i = bins.start[k]; i < bins.start[k + 1]; ++i) {
      const std::uint32_t a = bins.order[i];
      if (c.level[a] != level) mismatch[k] = 1.0;
      const bool pristine = is_pristine(c.kind[a]);
      const bool may = c.level[a] < level ? pristine : c.level[a] > level ? pristine || c.kind[a] == Kind::quiet : true;
      if (!s.remap_all && !may) allowed[k] = 0.0;
      stranded += !pristine && c.level[a] < level;
    }
  }
  comm.sum(count);
  comm.max(mismatch);
  comm.min(allowed);
  r.stranded = static_cast<std::size_t>(comm.sum(stranded));
  std::vector<double> remap(f.size(), 0.0);
  for (std::size_t k = 0; k < f.size(); ++k)
    remap[k] = count[k] > 0 && allowed[k] > 0 && (s.remap_all || mismatch[k] > 0) ? 1.0 : 0.0;
  // A remapped particle's cell may reach into leaves that hold no particle of their own (a
  // coarse cell over several fine leaves): they are remapped with it, or its material would
  // crowd into its own leaf's sites (masses 2 m, 1D). A leaf with particles of its own is
  // left as it is (pulling those in too would remap every quiet leaf next to a remapped one
  // at each regularisation, a chain along the burnt products that smeared the CJ state:
  // +5 % at the sonic point, 1D). Every leaf is a union of cells of the finest leaves'
  // lattice, so probing the centre of each such cell the particle's cell overlaps finds them
  // all; a cell inside its own leaf needs no probe. Each rank probes from its own particles.
  const double fine_leaf = s.per_leaf * s.fine_spacing;
  std::array<double, D> lo_f, hi_f;
  for (int d = 0; d < D; ++d) {
    lo_f[d] = f.leaf(0).lo[d];
    hi_f[d] = f.leaf(0).lo[d];
  }
  for (const auto& leaf : f.leaves())
    for (int d = 0; d < D; ++d) {
      lo_f[d] = std::min(lo_f[d], leaf.lo[d]);
      hi_f[d] = std::max(hi_f[d], leaf.lo[d] + leaf.size);
    }
  std::vector<double> filled = remap;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (remap[k] == 0) continue;
    const auto& own = f.leaf(k);
    for (std::uint32_t i = bins.start[k]; i < bins.start[k + 1]; ++i) {
      const std::uint32_t a = bins.order[i];
      const double half = 0.5 * std::pow(p.m[a] / p.rho[a], 1.0 / D);
      std::array<long, D> c0, n;
      bool inside_own = true;
      long cells = 1;
      for (int d = 0; d < D; ++d) {
        inside_own = inside_own && p.x[a][d] - half >= own.lo[d] && p.x[a][d] + half <= own.lo[d] + own.size;
        // The cells the cube overlaps with positive volume: one that a face only touches (the
        // aligned lattices' rule) is not one of them, to round-off.
        c0[d] = static_cast<long>(std::floor((p.x[a][d] - half - lo_f[d]) / fine_leaf + 1e-9));
        n[d] = static_cast<long>(std::ceil((p.x[a][d] + half - lo_f[d]) / fine_leaf - 1e-9)) - c0[d];
        cells *= n[d];
      }
      if (inside_own) continue;
      for (long q = 0; q < cells; ++q) {
        std::array<double, D> x;
        bool inside = true;
        for (long d = 0, rest = q; d < D; rest /= n[d], ++d) {
          x[d] = lo_f[d] + (static_cast<double>(c0[d] + rest % n[d]) + 0.5) * fine_leaf;
          inside = inside && x[d] >= lo_f[d] && x[d] < hi_f[d];
        }
        if (!inside) continue;
        const std::size_t j = f.locate(x);
        if (count[j] == 0) filled[j] = 1.0;  // empty: it holds no particle to probe further
      }
    }
  }
  comm.max(filled);
  for (std::size_t k = 0; k < f.size(); ++k) r.filled += filled[k] > 0 && remap[k] == 0;
  remap = std::move(filled);
  // Leaf k's lattice: n sites per side, `step` apart.
  auto sites_per_side = [&](std::size_t k) {
    return spacing.empty() ? s.per_leaf : std::max(1, static_cast<int>(std::lround(f.leaf(k).size / spacing[k])));
  };
  auto step_of = [&](std::size_t k) { return f.leaf(k).size / sites_per_side(k); };
  // Quiet material is merged (merged_by_initial_cell), one process only: a cell's members
  // may lie on two ranks, and the halo's kinds are not known here.
  const bool merge_quiet = !share.owns;
  std::vector<std::uint32_t> kept, remapped, remapped_leaves, merged, merged_leaf, split;
  std::vector<int> split_per_side;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const int level = f.leaf(k).level;
    for (std::uint32_t i = bins.start[k]; i < bins.start[k + 1]; ++i) {
      const std::uint32_t a = bins.order[i];
      if (remap[k] == 0 && (c.kind[a] == Kind::seed || c.kind[a] == Kind::disturbed) && c.level[a] < level) {
        split.push_back(a);
        split_per_side.push_back(1 << (level - c.level[a]));
      } else if (remap[k] == 0) kept.push_back(a);
      else if (merge_quiet && c.kind[a] == Kind::quiet) {
        merged.push_back(a);
        merged_leaf.push_back(static_cast<std::uint32_t>(k));
      } else remapped.push_back(a);
    }
    if (remap[k] > 0) remapped_leaves.push_back(static_cast<std::uint32_t>(k));
  }
  r.remapped_leaves = remapped_leaves.size();
  r.remapped = static_cast<std::size_t>(comm.sum(static_cast<long>(remapped.size() + merged.size())));
  r.split = static_cast<std::size_t>(comm.sum(static_cast<long>(split.size())));
  // The splits' shapes from the last evaluation's neighbours, while its halo and images are
  // still those the lists index (fill_halo below replaces them).
  std::vector<double> initial_side(split.size());
  std::vector<sph::Tensor<D>> J(split.size());
  for (std::size_t i = 0; i < split.size(); ++i) {
    const std::uint32_t a = split[i];
    initial_side[i] = s.spacing(c.level[a]);
    J[i] = deformation_of<D>(p, a, neighbours, p.m[a] / p.rho[a] / std::pow(initial_side[i], D));
  }
  if (!r.changed()) {
    r.after = r.before;
    return r;
  }
  // The old particles: this rank's remapped ones, then those of its halo in remapped leaves.
  if (share.fill_halo) share.fill_halo();
  const std::size_t own_old = remapped.size();
  for (std::size_t a = p.n_real; a < p.n_real + p.n_halo; ++a) {
    std::array<double, D> x;
    for (int d = 0; d < D; ++d) x[d] = p.x[a][d];
    bool inside = true;
    for (int d = 0; d < D; ++d) inside = inside && x[d] >= lo_f[d] && x[d] < hi_f[d];
    if (inside && remap[f.locate(x)] > 0) remapped.push_back(static_cast<std::uint32_t>(a));
  }
  const sph::ParticleSet<D> old = sph::subset(p, remapped);
  // The new sites around them: in a remapped leaf, where an old cell holds one. A leaf away
  // from every old particle (another rank's) is skipped.
  sph::Vec<D> old_lo = sph::Vec<D>::Constant(std::numeric_limits<double>::infinity()), old_hi = -old_lo;
  double widest = 0;
  for (std::size_t a = 0; a < old.n_real; ++a) {
    old_lo = old_lo.cwiseMin(old.x[a]);
    old_hi = old_hi.cwiseMax(old.x[a]);
    widest = std::max(widest, std::pow(old.m[a] / old.rho[a], 1.0 / D));
  }
  // A site's id is its place among every site of the remapped leaves (in leaf order, then
  // its own): the same on any number of ranks, though sites outside the material leave gaps.
  const CellOwner<D> owners(old);
  sph::ParticleSet<D> fresh;
  std::vector<double> cells;
  std::uint64_t numbered = p.next_id;
  for (std::uint32_t k : remapped_leaves) {
    const auto& leaf = f.leaf(k);
    const int n = sites_per_side(k);
    const double step = leaf.size / n;
    long sites = 1;
    for (int d = 0; d < D; ++d) sites *= n;
    const std::uint64_t first_id = numbered;
    numbered += static_cast<std::uint64_t>(sites);
    bool near = old.n_real > 0;
    for (int d = 0; d < D && near; ++d)
      near = leaf.lo[d] <= old_hi[d] + widest && leaf.lo[d] + leaf.size >= old_lo[d] - widest;
    if (!near) continue;
    for (long q = 0; q < sites; ++q) {
      sph::Vec<D> x;
      for (long d = 0, rest = q; d < D; ++d, rest /= n)
        x[d] = leaf.lo[d] + (static_cast<double>(rest % n) + 0.5) * step;
      const long owner = owners.owner(x);
      if (owner < 0) continue;
      const std::size_t j = fresh.size();
      fresh.resize_storage(j + 1);
      fresh.x[j] = x;
      fresh.h[j] = s.h_over_dx * step;
      fresh.material[j] = old.material[static_cast<std::size_t>(owner)];
      fresh.id[j] = first_id + static_cast<std::uint64_t>(q);
      cells.push_back(step);
    }
  }
  fresh.n_real = fresh.size();
  if (old.n_real > 0) r.transfer = transfer_by_overlap<D>(old, fresh, cells, own_old, true);
  // More new particles after the sites (an empty set takes theirs whole, optional fields too).
  auto join = [&fresh](sph::ParticleSet<D>&& more) {
    if (fresh.n_real == 0) fresh = std::move(more);
    else sph::append(fresh, more);
  };
  keep_own_sites(share, old, own_old, fresh, r.transfer);
  if (!merged.empty()) {
    std::vector<double> merge_step(merged.size());
    for (std::size_t i = 0; i < merged.size(); ++i) merge_step[i] = step_of(merged_leaf[i]);
    const sph::ParticleSet<D> quiet = sph::subset(p, merged);
    TransferReport merge_report;
    sph::ParticleSet<D> joined = merged_by_initial_cell(quiet, merged_leaf, merge_step, s.h_over_dx, numbered, merge_report);
    r.transfer.kinetic_to_heat += merge_report.kinetic_to_heat;
    join(std::move(joined));
  }
  std::vector<std::uint64_t> split_counts(split.size()), split_ids(split.size());
  for (std::size_t i = 0; i < split.size(); ++i) {
    split_ids[i] = p.id[split[i]];
    split_counts[i] = static_cast<std::uint64_t>(std::pow(split_per_side[i], D));
  }
  const std::vector<std::uint64_t> first_child = numbered_by_parent(comm, split_ids, split_counts, numbered);
  if (!split.empty()) {
    TransferReport split_report;  // nothing to heat: each child has its parent's velocity
    sph::ParticleSet<D> parts = split_by_cube(sph::subset(p, split), split_per_side, initial_side, J, first_child, split_report);
    join(std::move(parts));
  }
  fresh.next_id = numbered;
  r.created = static_cast<std::size_t>(comm.sum(static_cast<long>(fresh.n_real)));
  p = sph::subset(p, kept);
  sph::append(p, fresh);
  r.after = static_cast<std::size_t>(comm.sum(static_cast<long>(p.n_real)));
  r.kept = std::move(kept);
  return r;
}

}  // namespace ignis::coupling
