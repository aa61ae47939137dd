// Adaptive resolution through the grid (coupling/adaptive.hpp) on synthetic states whose
// answers are known: the bands of a 1D state with a shock, a burn zone, burnt material and
// material at rest; the forest fine in the band, coarse outside and 2:1 graded; mode e's
// re-zoning exact on pristine material, conservative to round-off elsewhere, never touching
// a seed; mode d's remap of everything conservative and, on a uniform state at its own
// lattice, the identity.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "coupling/adaptive.hpp"
#include "tests/dimensions.hpp"

using namespace ignis;

namespace {

struct Totals {
  std::array<double, 2> mass{};
  std::array<double, 3> momentum{};
  double energy = 0, burnt = 0;
};

template <int D>
Totals totals(const sph::ParticleSet<D>& p) {
  Totals t;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    t.mass[static_cast<std::size_t>(p.material[a])] += p.m[a];
    for (int k = 0; k < D; ++k) t.momentum[k] += p.m[a] * p.v[a][k];
    t.energy += p.m[a] * (p.e[a] + 0.5 * p.v[a].squaredNorm());
    if (!p.F.empty()) t.burnt += p.m[a] * p.F[a];
  }
  return t;
}

template <int D>
void expect_conserved(const Totals& a, const Totals& b, double scale) {
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(b.mass[k], a.mass[k], 1e-12 * std::max(1.0, a.mass[k])) << "material " << k;
  for (int k = 0; k < D; ++k) EXPECT_NEAR(b.momentum[k], a.momentum[k], 1e-12 * scale) << "axis " << k;
  EXPECT_NEAR(b.energy, a.energy, 1e-12 * scale);
  EXPECT_NEAR(b.burnt, a.burnt, 1e-12 * scale);
}

// A lattice of spacing dx over the box [lo, hi) (sites at (i + 1/2) dx from the origin, as
// the scene's), material 0, rho = 1, e = 0, at rest: pristine.
template <int D>
sph::ParticleSet<D> lattice(const sph::Vec<D>& lo, const sph::Vec<D>& hi, double dx, double h_over_dx) {
  sph::ParticleSet<D> p;
  Eigen::Array<long, D, 1> n, first;
  long total = 1;
  for (int k = 0; k < D; ++k) {
    first[k] = std::lround(lo[k] / dx);
    n[k] = std::lround((hi[k] - lo[k]) / dx);
    total *= n[k];
  }
  p.resize(static_cast<std::size_t>(total));
  p.F.assign(p.size(), 0.0);
  p.n_real = p.size();
  for (long q = 0; q < total; ++q) {
    for (long k = 0, rest = q; k < D; ++k, rest /= n[k - 1])
      p.x[q][k] = (static_cast<double>(first[k] + rest % n[k]) + 0.5) * dx;
    p.rho[q] = 1.0;
    p.m[q] = std::pow(dx, D);
    p.h[q] = h_over_dx * dx;
  }
  p.record_initial_positions();
  return p;
}

coupling::AdaptSettings settings_1d() {
  coupling::AdaptSettings s;
  s.fine_spacing = 1e-3;
  s.levels = 3;
  s.per_leaf = 4;  // leaves of 4e-3 at the finest, 3.2e-2 at the coarsest
  s.h_over_dx = 2;
  s.lead = 0.1;
  s.coarsen_burnt = true;  // the burning state's products below 2 are quiet
  return s;
}

// On [0, 8) at the finest spacing 1e-3: fully burnt products below 2 (F = 1, compressed,
// moving: quiet), shocked and burning material on [2, 5) (F = 0.5, P = 5: seeds), pristine
// material at rest above 5.
sph::ParticleSet<1> burning_state() {
  auto p = lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(8.0), 1e-3, 2.0);
  for (std::size_t a = 0; a < p.n_real; ++a) {
    const double x = p.x[a][0];
    if (x < 5.0) {
      p.rho[a] = 1.4;
      p.e[a] = 0.7;
      p.v[a][0] = 0.3;
      p.P[a] = 5.0;
      p.m[a] = 1.4e-3;  // compressed: the spacing is the lattice's
      p.F[a] = x < 2.0 ? 1.0 : 0.5;
      p.div_v[a] = x > 4.99 ? -10.0 : 0.0;
    }
  }
  return p;
}

TEST(Adaptive, ParticlesAreClassifiedByTheirState) {
  const auto p = burning_state();
  const auto s = settings_1d();
  const auto c = coupling::classify(p, coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2)), s);
  auto kind_at = [&](double x) { return c.kind[static_cast<std::size_t>(x / 1e-3)]; };
  EXPECT_EQ(kind_at(1.0), coupling::Kind::quiet);  // fully burnt
  EXPECT_EQ(kind_at(3.0), coupling::Kind::seed);   // burning
  EXPECT_EQ(kind_at(4.995), coupling::Kind::seed); // the shock
  EXPECT_EQ(kind_at(6.0), coupling::Kind::pristine_at_rest);
  EXPECT_EQ(c.seeds, 3000u);
  EXPECT_EQ(c.level[0], 3);  // the finest spacing's own level
}

// Quiet material in motion is coarsened by merging, not onto a lattice: the burnt products
// of burning_state moved 0.3 of a spacing off their initial positions, with a velocity and
// energy that vary along them. Each coarse particle below x = 1 (the coarsest level, 8 fine
// spacings) is the merger of the 8 whose initial positions share its cell: their mass,
// momentum and energy, at their centre of mass (the cell's centre moved as they did), with
// their volume, so that the merged particles tile the space the old ones filled. A lattice
// at the leaves' boxes would have put the sites 0.3 spacings off the material.
TEST(Adaptive, QuietMaterialInMotionIsMergedByTheCellsOfItsInitialPositions) {
  auto p = burning_state();
  for (std::size_t a = 0; a < p.n_real; ++a) {
    if (p.x[a][0] >= 2.0) continue;
    p.v[a][0] = 0.3 + 0.1 * p.x0[a][0];
    p.e[a] = 0.7 + 0.05 * p.x0[a][0];
    p.x[a][0] += 0.3e-3;
  }
  const auto s = settings_1d();
  const auto before = totals(p);
  const auto c = coupling::classify(p, coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2)), s);
  const coupling::SeedBand<1> band(p, c, s.lead);
  const auto f = coupling::forest_over<1>(p, s, [&](const grid::Leaf<1>& l) { return band.near(l); });
  const auto r = coupling::regularise_on<1>(f, p, c, s);
  EXPECT_GT(r.remapped, 0u);
  expect_conserved<1>(before, totals(p), before.energy);
  std::size_t merged = 0;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    const double x0 = p.x0[a][0];
    if (x0 >= 1.0) continue;
    ++merged;
    const double cell = 8e-3, centre = (std::floor(x0 / cell) + 0.5) * cell;
    EXPECT_NEAR(x0, centre, 1e-12) << "particle at " << p.x[a][0];
    EXPECT_NEAR(p.x[a][0], centre + 0.3e-3, 1e-12);
    EXPECT_NEAR(p.m[a], 8 * 1.4e-3, 1e-15);
    EXPECT_NEAR(p.rho[a], 1.4, 1e-12);  // the members' mass over their volume
    EXPECT_NEAR(p.v[a][0], 0.3 + 0.1 * centre, 1e-12);  // the mean of a linear field
    EXPECT_DOUBLE_EQ(p.h[a], 2 * cell);
  }
  EXPECT_EQ(merged, 125u);  // [0, 1) in cells of 8e-3
  // Done again on the result, nothing changes: merged material is at its leaf's level.
  const auto c2 = coupling::classify(p, coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2)), s);
  const coupling::SeedBand<1> band2(p, c2, s.lead);
  const auto f2 = coupling::forest_over<1>(p, s, [&](const grid::Leaf<1>& l) { return band2.near(l); });
  EXPECT_EQ(coupling::regularise_on<1>(f2, p, c2, s).remapped, 0u);
}

TEST(Adaptive, TheForestIsFineWithinTheLeadOfTheSeedsAndCoarseElsewhere) {
  const auto p = burning_state();
  const auto s = settings_1d();
  const auto c = coupling::classify(p, coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2)), s);
  const coupling::SeedBand<1> band(p, c, s.lead);
  const auto f = coupling::forest_over<1>(p, s, [&](const grid::Leaf<1>& l) { return band.near(l); });
  auto level_at = [&f](double x) { return f.leaf(f.locate({x})).level; };
  EXPECT_EQ(level_at(2.0), 3);
  EXPECT_EQ(level_at(1.91), 3);   // within 0.1 of the first seed at 2.0005
  EXPECT_EQ(level_at(5.09), 3);   // within 0.1 ahead of the shock
  EXPECT_EQ(level_at(1.0), 0);    // burnt, far from the band
  EXPECT_EQ(level_at(6.0), 0);    // at rest, far ahead
  EXPECT_LT(level_at(1.75), 3);   // graded 2:1 in between
  for (const auto& face : f.faces()) EXPECT_LE(std::abs(f.leaf(face.low).level - f.leaf(face.high).level), 1);
}

// The band reaches far only toward pristine material, and each seed as far as its own signal
// runs. burning_state's seeds on [2, 4) carry c + |v| = 10, those on [4, 5) 2; travel 0.01,
// reach 0.005: the band runs 0.025 ahead of the shock at 5 (the slow seeds' lead; the fast
// ones' 0.105 ends at 4.105, inside the seeds) and only 0.005 into the burnt (quiet) material
// below 2. One lead for all (0.105) reaches 0.105 both ways.
TEST(Adaptive, TheBandLeadsEachSeedsOwnSignalIntoPristineMaterialOnly) {
  const auto p = burning_state();
  const auto s = settings_1d();
  const auto c = coupling::classify(p, coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2)), s);
  std::vector<double> signal(p.n_real, 0.0);
  for (std::size_t a = 0; a < p.n_real; ++a) signal[a] = p.x[a][0] < 4.0 ? 10.0 : 2.0;
  const coupling::SeedBand<1> band(p, c, signal, 0.01, 0.005, 0.005, 10.0);
  EXPECT_DOUBLE_EQ(band.lead(), 0.105);
  auto in_band = [&band](double lo, double size) { return band.near(grid::Leaf<1>{3, {lo}, size}); };
  EXPECT_TRUE(in_band(5.02, 1e-3));    // within 0.025 of the last seed (4.9995), pristine
  EXPECT_FALSE(in_band(5.03, 1e-3));   // beyond it
  EXPECT_TRUE(in_band(1.996, 1e-3));   // within the reach of the first seed (2.0005), burnt
  EXPECT_FALSE(in_band(1.99, 1e-3));   // within the fast seeds' lead, but nothing pristine there
  const coupling::SeedBand<1> one_lead(p, c, 0.105);
  EXPECT_TRUE(one_lead.near(grid::Leaf<1>{3, {5.1}, 1e-3}));
  EXPECT_TRUE(one_lead.near(grid::Leaf<1>{3, {1.9}, 1e-3}));
}

// Released explosive (below the quiet pressure, not compressing) is quiet, burning or not;
// the flyer in the same state is not (a thin body coarsened loses its lattice sites).
TEST(Adaptive, ReleasedExplosiveIsQuietAndTheFlyerNever) {
  auto p = burning_state();
  for (std::size_t a = 0; a < p.n_real; ++a) {
    if (p.x[a][0] >= 5.0) continue;
    p.P[a] = 0.5;
    p.div_v[a] = 0.1;
    p.F[a] = p.x[a][0] < 3.0 ? 0.0 : 0.4;
    p.material[a] = p.x[a][0] < 1.0 ? 0 : 1;
  }
  const auto pristine = coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2));
  auto s = settings_1d();
  s.quiet_pressure = 1.0;
  s.explosive = 1;
  const auto c = coupling::classify(p, pristine, s);
  auto kind_at = [&](double x) { return c.kind[static_cast<std::size_t>(x / 1e-3)]; };
  EXPECT_EQ(kind_at(0.5), coupling::Kind::seed);   // the flyer
  EXPECT_EQ(kind_at(2.0), coupling::Kind::quiet);  // unburnt explosive, released
  EXPECT_EQ(kind_at(4.0), coupling::Kind::quiet);  // burning explosive, released
  s.quiet_pressure = 0.4;                          // now above it: a seed again
  EXPECT_EQ(coupling::classify(p, pristine, s).kind[4000], coupling::Kind::seed);
}

// By default (resolution.coarsen_burnt unset) fully burnt products are disturbed: neither
// quiet (mode ahead never coarsens them) nor seeds.
TEST(Adaptive, BurntProductsAreLeftAloneUnlessTheyMayBeCoarsened) {
  const auto p = burning_state();
  auto s = settings_1d();
  s.coarsen_burnt = false;
  const auto c = coupling::classify(p, coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2)), s);
  EXPECT_EQ(c.kind[1000], coupling::Kind::disturbed);  // x = 1: fully burnt
  EXPECT_EQ(c.kind[3000], coupling::Kind::seed);       // burning
  EXPECT_EQ(c.seeds, 3000u);
}

// The shock band by the indicator -h div v / c: on [2, 5) inert shocked material (P = 5)
// released behind its shock (div v = +1), the shock itself on [4.99, 5) (div v = -10, so
// -h div v / c = 2e-3 x 10 / 2 = 0.01). With the indicator at 0.005 only the shock seeds
// the band and the released material is disturbed (neither seed nor quiet): the band (lead
// 0.1) leaves [2, 4.8) coarse. Unset, every disturbed particle seeds, as before.
TEST(Adaptive, TheShockIndicatorDrawsTheBandAroundTheShockOnly) {
  auto p = burning_state();
  for (std::size_t a = 0; a < p.n_real; ++a) {
    p.c[a] = 2.0;
    if (p.x[a][0] < 5.0) {
      p.F[a] = 0.0;
      p.div_v[a] = p.x[a][0] > 4.99 ? -10.0 : 1.0;
    }
  }
  const auto pristine = coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2));
  auto s = settings_1d();
  const auto all = coupling::classify(p, pristine, s);
  EXPECT_EQ(all.seeds, 5000u);
  s.shock_indicator = 0.005;
  const auto c = coupling::classify(p, pristine, s);
  auto kind_at = [&](double x) { return c.kind[static_cast<std::size_t>(x / 1e-3)]; };
  EXPECT_EQ(kind_at(4.995), coupling::Kind::seed);
  EXPECT_EQ(kind_at(3.0), coupling::Kind::disturbed);
  EXPECT_EQ(kind_at(6.0), coupling::Kind::pristine_at_rest);
  EXPECT_EQ(c.seeds, 10u);
  s.shock_indicator = 0.02;  // above the shock's 0.01: nothing seeds
  EXPECT_EQ(coupling::classify(p, pristine, s).seeds, 0u);
  const coupling::SeedBand<1> band(p, c, s.lead);
  const auto f = coupling::forest_over<1>(p, s, [&](const grid::Leaf<1>& l) { return band.near(l); });
  auto level_at = [&f](double x) { return f.leaf(f.locate({x})).level; };
  EXPECT_EQ(level_at(4.95), 3);
  EXPECT_EQ(level_at(5.05), 3);
  EXPECT_EQ(level_at(3.0), 0);
}

// Every particle's neighbours within 2 h on a 1D lattice (brute force over the sorted sites).
sph::NeighbourList lattice_neighbours(const sph::ParticleSet<1>& p) {
  sph::NeighbourList nl;
  nl.offset.push_back(0);
  for (std::size_t a = 0; a < p.n_real; ++a) {
    for (std::size_t b = a >= 8 ? a - 8 : 0; b < std::min(p.n_real, a + 9); ++b)
      if (b != a && std::abs(p.x[a][0] - p.x[b][0]) < 2.0 * p.h[a]) nl.index.push_back(static_cast<std::uint32_t>(b));
    nl.offset.push_back(static_cast<std::uint32_t>(nl.index.size()));
  }
  return nl;
}

// The burn band by |grad F| h. The SPH gradient of F = x / 8 on the lattice (h = 2 dx) is
// 1/8 to its lattice moment (0.4 %; 1 % asserted) away from the ends. On the burning state
// with F = 1 below 2 and 0.5 on [2, 5), with the gradient at 0.05, only the front at 2
// seeds (the step of 0.5 seen through the kernel: |grad F| h of 0.14 one spacing from it,
// below 0.05 from 1.5 h on: two particles a side) and the shock at 5 (its ten particles,
// by the indicator); the uniformly burning material between is disturbed.
TEST(Adaptive, TheBurnGradientDrawsTheBandAroundTheFrontOnly) {
  auto ramp = lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-2, 2.0);
  ramp.F.assign(ramp.size(), 0.0);
  for (std::size_t a = 0; a < ramp.n_real; ++a) ramp.F[a] = ramp.x[a][0] / 8.0;
  const auto g = coupling::burn_steepness(ramp, lattice_neighbours(ramp));
  for (std::size_t a = 10; a + 10 < ramp.n_real; ++a) EXPECT_NEAR(g[a] / ramp.h[a], 0.125, 0.00125) << a;

  auto p = burning_state();
  for (std::size_t a = 0; a < p.n_real; ++a) p.c[a] = 2.0;
  const auto pristine = coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2));
  auto s = settings_1d();
  s.shock_indicator = 0.005;
  s.burn_gradient = 0.05;
  EXPECT_THROW(coupling::classify(p, pristine, s), std::invalid_argument);
  const auto steep = coupling::burn_steepness(p, lattice_neighbours(p));
  const auto c = coupling::classify(p, pristine, s, steep);
  auto kind_at = [&](double x) { return c.kind[static_cast<std::size_t>(x / 1e-3)]; };
  EXPECT_GT(steep[2000], 0.2);
  EXPECT_EQ(kind_at(1.9995), coupling::Kind::seed);  // the front, burnt side
  EXPECT_EQ(kind_at(2.0005), coupling::Kind::seed);  // the front, burning side
  EXPECT_EQ(kind_at(1.0), coupling::Kind::quiet);    // burnt, behind it
  EXPECT_EQ(kind_at(3.0), coupling::Kind::disturbed);
  EXPECT_EQ(kind_at(4.995), coupling::Kind::seed);   // the shock
  EXPECT_EQ(c.seeds, 14u);
  s.burn_gradient = 0;  // the F window: all of [2, 5) burns
  EXPECT_EQ(coupling::classify(p, pristine, s).seeds, 3000u);
}

// Mode e on the burning state: the seeds stay as they are (their ids, their state), the
// pristine material ahead is coarsened exactly (rho, e, v, x0 = x bit for bit), the burnt
// material coarsened conservatively; totals to round-off.
TEST(Adaptive, AheadZoningTouchesNoSeedAndIsExactOnPristineMaterial) {
  auto p = burning_state();
  const auto s = settings_1d();
  const auto before = totals(p);
  const auto c = coupling::classify(p, coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2)), s);
  const coupling::SeedBand<1> band(p, c, s.lead);
  const auto f = coupling::forest_over<1>(p, s, [&](const grid::Leaf<1>& l) { return band.near(l); });
  const std::uint64_t first_new = p.next_id;
  const auto r = coupling::regularise_on<1>(f, p, c, s);
  EXPECT_GT(r.remapped, 0u);
  EXPECT_LT(r.after, r.before);
  EXPECT_EQ(r.stranded, 0u);
  expect_conserved<1>(before, totals(p), before.energy);
  std::set<std::uint64_t> seen;
  std::size_t seeds = 0;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    EXPECT_TRUE(seen.insert(p.id[a]).second) << "id " << p.id[a] << " twice";
    const double x = p.x[a][0];
    if (x > 2.0 && x < 5.0) {  // a seed: kept
      EXPECT_LT(p.id[a], first_new);
      EXPECT_EQ(p.F[a], 0.5);
      ++seeds;
    }
    if (x > 5.5) {  // pristine, coarsened
      EXPECT_GE(p.id[a], first_new);
      EXPECT_EQ(p.rho[a], 1.0);
      EXPECT_EQ(p.e[a], 0.0);
      EXPECT_EQ(p.v[a][0], 0.0);
      EXPECT_EQ(p.x0[a][0], x);
      EXPECT_NEAR(p.m[a], 8e-3, 1e-13);  // rho0 times the coarsest spacing, to round-off
      EXPECT_DOUBLE_EQ(p.h[a], 2 * 8e-3);
    }
    if (x < 1.5) {
      EXPECT_EQ(p.F[a], 1.0);  // burnt, coarsened: still burnt
    }
    EXPECT_GE(p.F[a], 0.0);
    EXPECT_LE(p.F[a], 1.0);
  }
  EXPECT_EQ(seeds, 3000u);  // every seed inside (2, 5)
  // Done again on the result, nothing changes: the zoning is a fixed point.
  const auto c2 = coupling::classify(p, coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2)), s);
  const coupling::SeedBand<1> band2(p, c2, s.lead);
  const auto f2 = coupling::forest_over<1>(p, s, [&](const grid::Leaf<1>& l) { return band2.near(l); });
  EXPECT_EQ(coupling::regularise_on<1>(f2, p, c2, s).remapped, 0u);
}

// Disturbed coarse material that the band reaches (a wave got there first) is split to its
// leaf's level, never left coarse: on [0, 2.048) at the coarsest spacing, compressed to
// 1.25 rho0 and moving, with a burning layer on [0.5, 0.6) that draws the band. Every
// particle ends at its leaf's level (its mass rho0 times the leaf's spacing); the children
// carry their parent's state bit for bit; their x0 lie on the initial lattice of the
// parent's cell and their positions at 1 / 1.25 of those offsets about the parent (its
// compression); mass, momentum, energy and m F are conserved to round-off; ids unique.
TEST(Adaptive, DisturbedMaterialCoarserThanItsLeafIsSplitToItsLevel) {
  auto s = settings_1d();
  s.coarsen_burnt = false;
  auto p = lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(2.048), 8e-3, 2.0);  // the coarsest spacing
  for (std::size_t a = 0; a < p.n_real; ++a) {
    p.x[a][0] = 0.8 * p.x[a][0] + 0.01;  // compressed by 1.25 and displaced
    p.rho[a] = 1.25;
    p.v[a][0] = 0.2;
    p.e[a] = 0.03;
    p.P[a] = 2.0;
    if (p.x0[a][0] > 0.5 && p.x0[a][0] < 0.6) p.F[a] = 0.5;
  }
  const auto before = totals(p);
  const auto c = coupling::classify(p, coupling::pristine_state_of(lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(1.0), 1e-3, 2)), s);
  const coupling::SeedBand<1> band(p, c, s.lead);
  const auto f = coupling::forest_over<1>(p, s, [&](const grid::Leaf<1>& l) { return band.near(l); });
  const std::uint64_t first_new = p.next_id;
  const std::size_t n_before = p.n_real;
  const auto r = coupling::regularise_on<1>(f, p, c, s);
  ASSERT_GT(r.split, 0u);
  EXPECT_EQ(r.split, r.stranded);
  EXPECT_EQ(r.after, n_before - r.split + r.created);
  expect_conserved<1>(before, totals(p), before.energy);
  std::set<std::uint64_t> seen;
  std::size_t children = 0;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    EXPECT_TRUE(seen.insert(p.id[a]).second) << "id " << p.id[a] << " twice";
    const int level = f.leaf(f.locate({p.x[a][0]})).level;
    const double spacing = s.spacing(level);
    EXPECT_NEAR(p.m[a], spacing, 1e-15) << "at x = " << p.x[a][0];
    EXPECT_EQ(p.rho[a], 1.25);
    EXPECT_EQ(p.v[a][0], 0.2);
    EXPECT_EQ(p.e[a], 0.03);
    EXPECT_NEAR(p.h[a], 2.0 * spacing, 1e-15);
    // x0 on the scene's lattice of the particle's level: sites at (i + 1/2) spacing.
    const double site = p.x0[a][0] / spacing - 0.5;
    EXPECT_NEAR(site, std::round(site), 1e-9) << "x0 = " << p.x0[a][0];
    EXPECT_NEAR(p.x[a][0], 0.8 * p.x0[a][0] + 0.01, 1e-12);
    children += p.id[a] >= first_new;
  }
  EXPECT_EQ(children, r.created);
}

// The deformation a split follows, fitted to the neighbours' initial and current offsets:
// a 2D lattice compressed along x by 1.3 and sheared (x += 0.2 y) gives J = [[1/1.3, 0.2],
// [0, 1]] exactly, scaled to the particle's own volume ratio; without neighbour lists, or
// with too few neighbours, the isotropic volume_ratio^(1/2) I.
TEST(Adaptive, TheSplitFollowsTheDeformationOfItsNeighbourhood) {
  sph::ParticleSet<2> p;
  p.resize(9);
  p.n_real = 9;
  sph::Tensor<2> J;
  J << 1.0 / 1.3, 0.2, 0.0, 1.0;
  for (int i = 0; i < 9; ++i) {
    p.x0[i] = sph::Vec<2>(0.01 * (i % 3), 0.01 * (i / 3));
    p.x[i] = J * p.x0[i] + sph::Vec<2>(0.5, -0.2);
  }
  sph::NeighbourList nl;
  nl.offset.assign(10, 0);
  for (std::uint32_t b = 0; b < 9; ++b)
    if (b != 4) nl.index.push_back(b);
  for (int a = 5; a < 10; ++a) nl.offset[a] = 8;  // particle 4, the centre, has the eight
  const double ratio = 1.0 / 1.3;
  const sph::Tensor<2> fit = coupling::deformation_of<2>(p, 4, &nl, ratio);
  EXPECT_NEAR((fit - J).norm(), 0.0, 1e-12);
  const sph::Tensor<2> iso = coupling::deformation_of<2>(p, 4, nullptr, ratio);
  EXPECT_NEAR((iso - std::sqrt(ratio) * sph::Tensor<2>::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((coupling::deformation_of<2>(p, 0, &nl, ratio) - iso).norm(), 0.0, 1e-15);  // no neighbours
}

// Pristine coarse material beside a moving flyer (a seed) is refined to the finest spacing
// within the lead, exactly: the new particles sit on the scene's fine lattice with the rest
// state and their own positions as x0.
TEST(Adaptive, PristineMaterialIsRefinedExactlyAheadOfAFlyer) {
  auto s = settings_1d();
  auto p = lattice<1>(sph::Vec<1>(0.0), sph::Vec<1>(2.048), 8e-3, 2.0);  // the coarsest spacing
  auto flyer = lattice<1>(sph::Vec<1>(-0.05), sph::Vec<1>(0.0), 1e-3, 2.0);
  for (std::size_t a = 0; a < flyer.n_real; ++a) {
    flyer.v[a][0] = 2.0;
    flyer.material[a] = 1;
  }
  sph::append(p, flyer);
  for (std::size_t a = 0; a < p.n_real; ++a) p.id[a] = a;
  p.next_id = p.n_real;
  const auto pristine = coupling::pristine_state_of(p);
  const auto before = totals(p);
  const auto c = coupling::classify(p, pristine, s);
  const coupling::SeedBand<1> band(p, c, s.lead);
  const auto f = coupling::forest_over<1>(p, s, [&](const grid::Leaf<1>& l) { return band.near(l); });
  const auto r = coupling::regularise_on<1>(f, p, c, s);
  EXPECT_GT(r.after, r.before);
  expect_conserved<1>(before, totals(p), before.energy);
  std::size_t fine = 0;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    if (p.material[a] != 0) continue;
    const double x = p.x[a][0];
    EXPECT_EQ(p.rho[a], 1.0);
    EXPECT_EQ(p.v[a][0], 0.0);
    EXPECT_EQ(p.x0[a][0], x);
    if (x < 0.1) {  // within the lead of the flyer: the finest lattice
      EXPECT_NEAR(std::fmod(x / 1e-3, 1.0), 0.5, 1e-9) << x;
      EXPECT_NEAR(p.m[a], 1e-3, 1e-14);  // rho0 times the finest spacing, to the overlaps' round-off
      ++fine;
    }
  }
  EXPECT_EQ(fine, 100u);
}

// Mode d remaps everything: on a disturbed 2D state every total is conserved to round-off
// and F stays in [0, 1]; on a uniform state on its own finest lattice the remap is the
// identity (positions, densities, energies, velocities bit for bit).
TEST(Adaptive, GridRemapConservesAndIsTheIdentityOnAUniformState) {
  coupling::AdaptSettings s;
  s.fine_spacing = 0.01;
  s.levels = 2;
  s.per_leaf = 3;
  s.h_over_dx = 1.5;
  s.remap_all = true;
  auto p = lattice<2>(sph::Vec<2>(0.0, 0.0), sph::Vec<2>(1.2, 0.6), 0.01, 1.5);
  const auto pristine = coupling::pristine_state_of(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t a = 0; a < p.n_real; ++a) {
    if (p.x[a][0] > 0.4) continue;
    p.material[a] = p.x[a][1] < 0.3 ? 1 : 0;
    p.v[a] = sph::Vec<2>(1 + 0.3 * u(rng), 0.2 * u(rng));
    p.rho[a] *= 1.2 + 0.1 * u(rng);
    p.x[a] += 0.002 * sph::Vec<2>(u(rng), u(rng));
    p.e[a] = 0.5 + 0.1 * u(rng);
    p.F[a] = 0.5 + 0.5 * u(rng);
    p.P[a] = 3;
  }
  const auto before = totals(p);
  const auto c = coupling::classify(p, pristine, s);
  const coupling::SeedBand<2> band(p, c, 0.05);
  const auto f = coupling::forest_over<2>(p, s, [&](const grid::Leaf<2>& l) { return band.near(l); });
  coupling::regularise_on<2>(f, p, c, s);
  expect_conserved<2>(before, totals(p), before.energy);
  for (std::size_t a = 0; a < p.n_real; ++a) {
    EXPECT_GE(p.F[a], 0.0);
    EXPECT_LE(p.F[a], 1.0);
  }

  auto q = lattice<2>(sph::Vec<2>(0.0, 0.0), sph::Vec<2>(0.36, 0.36), 0.01, 1.5);
  for (std::size_t a = 0; a < q.n_real; ++a) {
    q.v[a] = sph::Vec<2>(0.7, -0.1);
    q.e[a] = 0.25;
  }
  const auto original = q;
  const auto cq = coupling::classify(q, coupling::pristine_state_of(original), s);
  const auto fq = coupling::forest_over<2>(q, s, [](const grid::Leaf<2>&) { return true; });  // all finest
  coupling::regularise_on<2>(fq, q, cq, s);
  ASSERT_EQ(q.n_real, original.n_real);
  std::vector<std::size_t> by_position(q.n_real);
  for (std::size_t a = 0; a < q.n_real; ++a) {
    std::size_t best = 0;
    for (std::size_t b = 0; b < original.n_real; ++b)
      if ((original.x[b] - q.x[a]).squaredNorm() < (original.x[best] - q.x[a]).squaredNorm()) best = b;
    EXPECT_LT((original.x[best] - q.x[a]).norm(), 1e-14);
    EXPECT_EQ(q.rho[a], original.rho[best]);
    EXPECT_EQ(q.e[a], original.e[best]);
    EXPECT_EQ(q.v[a], original.v[best]);
    EXPECT_NEAR(q.m[a], original.m[best], 1e-15);
  }
}

}  // namespace

namespace {

template <class T>
class CurveTest : public ::testing::Test {};
TYPED_TEST_SUITE(CurveTest, test::AllDimensions);

// Particles sorted along the forest's frame (coupling::curve_frame_of) are in the forest's
// leaf order: binning them afterwards is the identity, each leaf's particles one range. A
// brick of 3 x 2 x 3 trees (not a power of 2, whose tree order p4est embeds in 4 x 2 x 4)
// off the origin, refined toward two points to its deepest level, and points all over it.
TYPED_TEST(CurveTest, TheForestsLeavesAreInItsFramesCurveOrder) {
  constexpr int D = TypeParam::D;
  std::array<double, D> lo{}, near{}, far{};
  std::array<int, D> trees{};
  const int per[3] = {3, 2, 3};
  for (int k = 0; k < D; ++k) {
    trees[k] = per[k];
    lo[k] = -0.7 + 0.4 * k;
    near[k] = lo[k] + 0.26;
    far[k] = lo[k] + 0.5 * per[k] - 0.13;
  }
  grid::Forest<D> f(lo, 0.5, trees, 1, 5);
  for (const auto& point : {near, far})
    for (int r = 0; r < 5; ++r) {
      std::vector<int> tags(f.size(), 0);
      tags[f.locate(point)] = 1;
      f.adapt(tags);
    }
  ASSERT_EQ(f.leaf(f.locate(near)).level, 5);
  std::mt19937 rng(11);
  sph::ParticleSet<D> p;
  p.resize(3000);
  p.n_real = p.size();
  for (auto& x : p.x)
    for (int k = 0; k < D; ++k)
      x[k] = std::uniform_real_distribution<double>(lo[k], lo[k] + 0.5 * per[k])(rng);
  const sph::CurveFrame<D> frame = coupling::curve_frame_of(f);
  sph::sort_along_curve(p, &frame);
  const grid::Bins b = grid::bin_points<D>(f, coupling::points_of(p));
  std::size_t moved = 0;
  for (std::size_t i = 0; i < p.size(); ++i) moved += b.order[i] != i;
  EXPECT_EQ(moved, 0u);
  // The bounding cube's curve is not the forest's: the same points sorted along it are not
  // in leaf order (the test tells the two frames apart).
  sph::sort_along_curve(p);
  const grid::Bins own = grid::bin_points<D>(f, coupling::points_of(p));
  moved = 0;
  for (std::size_t i = 0; i < p.size(); ++i) moved += own.order[i] != i;
  if (D > 1) {
    EXPECT_GT(moved, 0u);
  }
}

}  // namespace
