// The distributed run (parallel/domain.hpp) under mpirun -np 1 and -np 2: the halo holds
// every particle within the kernel's reach of a rank's own while particles cross rank
// boundaries (and periodic ones), the partition balances its weights, and 2D and 3D runs
// over the ranks (flyers, every resolution mode, a periodic slice, Sedov's periodic box)
// give the serial run's gauges, burn, state and conservation to round-off, and the PETSc h
// field solved over the ranks is the serial one.
#include <gtest/gtest.h>
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "coupling/h_field.hpp"
#include "parallel/domain.hpp"
#include "particles/ghosts.hpp"
#include "src/deck/config.hpp"
#include "src/deck/deck.hpp"
#include "src/diagnostics/gauges.hpp"
#include "src/driver/resolution_stage.hpp"
#include "src/driver/simulation.hpp"
#include "src/io/archive.hpp"
#include "tests/test_support.hpp"
#include "src/scene/make_scene.hpp"

namespace ignis {
namespace {

parallel::Comm world() { return parallel::Comm(MPI_COMM_WORLD); }

// A lattice of n x n particles of spacing dx in [0, n dx)^2, with velocity `shear` (y, 0):
// the rows slide past each other, so particles leave their ranks' leaves every few steps.
sph::ParticleSet<2> sheared_lattice(int n, double dx, double shear) {
  sph::ParticleSet<2> p;
  p.resize(static_cast<std::size_t>(n * n));
  p.n_real = p.size();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto a = static_cast<std::size_t>(i * n + j);
      p.x[a] = {(i + 0.5) * dx, (j + 0.5) * dx};
      p.v[a] = {shear * p.x[a][1], 0.0};
      p.h[a] = 1.5 * dx;
      p.m[a] = dx * dx;
      p.rho[a] = 1.0;
    }
  return p;
}

struct Located {
  std::uint64_t id;
  double x, y, h;
};

// Every rank's real particles, on every rank.
std::vector<Located> gather(const sph::ParticleSet<2>& p) {
  std::vector<Located> mine;
  for (std::size_t a = 0; a < p.n_real; ++a) mine.push_back({p.id[a], p.x[a][0], p.x[a][1], p.h[a]});
  int n = static_cast<int>(mine.size() * sizeof(Located)), ranks = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  std::vector<int> counts(static_cast<std::size_t>(ranks)), at(static_cast<std::size_t>(ranks) + 1, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 0; r < ranks; ++r) at[r + 1] = at[r] + counts[r];
  std::vector<Located> all(static_cast<std::size_t>(at[ranks]) / sizeof(Located));
  MPI_Allgatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, MPI_COMM_WORLD);
  return all;
}

// The halo test: particles drift with the shear for 60 steps of 0.3 h at the fastest row;
// after every migration and fill, each rank's real and halo particles are compared with the
// brute-force set of every particle within reach of one of its own. Exact: a set test.
TEST(Halo, HoldsEveryParticleWithinReachWhileParticlesCrossRanks) {
  const int n = 40;
  const double dx = 0.01, h = 1.5 * dx, reach = 2.0 * h;
  const double shear = 1.0;  // the top row moves 0.4 mm/us
  sph::ParticleSet<2> p = sheared_lattice(n, dx, shear);
  const std::size_t total = p.size();
  parallel::Domain<2> d(world(), {0.0, 0.0}, {n * dx, n * dx}, reach * 1.05, 0.1);
  d.distribute(p);
  const double dt = 0.3 * h / (shear * n * dx);
  sph::Rates<2> r;
  long migrations = 0;
  for (int step = 0; step < 60; ++step) {
    r.dv.assign(p.n_real, sph::Vec<2>::Zero());
    r.dx = std::vector<sph::Vec<2>>(p.v.begin(), p.v.begin() + static_cast<long>(p.n_real));
    if (d.must_migrate(p, r, dt, 1000)) {
      d.migrate(p);
      ++migrations;
    }
    p.drop_ghosts();
    d.fill(p);
    const auto all = gather(p);
    ASSERT_EQ(all.size(), total);
    std::set<std::uint64_t> ids;
    for (const auto& q : all) ids.insert(q.id);
    ASSERT_EQ(ids.size(), total) << "a particle is on two ranks, or lost";
    std::set<std::uint64_t> here;
    for (std::size_t a = 0; a < p.size(); ++a) here.insert(p.id[a]);
    EXPECT_EQ(here.size(), p.size()) << "a halo copy of a particle this rank holds";
    for (std::size_t a = 0; a < p.n_real; ++a)
      for (const auto& q : all) {
        const double dist = std::hypot(q.x - p.x[a][0], q.y - p.x[a][1]);
        if (dist < reach) {
          ASSERT_TRUE(here.count(q.id)) << "step " << step << ": id " << q.id << " missing";
        }
      }
    // The halo copies carry their owners' state.
    std::map<std::uint64_t, std::pair<double, double>> at;
    for (const auto& q : all) at[q.id] = {q.x, q.y};
    for (std::size_t k = p.n_real; k < p.size(); ++k) {
      EXPECT_EQ(at[p.id[k]].first, p.x[k][0]);
      EXPECT_EQ(at[p.id[k]].second, p.x[k][1]);
    }
    for (std::size_t a = 0; a < p.n_real; ++a) p.x[a] += dt * p.v[a];
  }
  if (world().distributed()) {
    EXPECT_GT(d.stats().migrations, 2) << "the shear should have moved particles across";
  }
  EXPECT_EQ(migrations, d.stats().migrations);
}

// Fine particles beside coarse ones (h 4x larger for x > L / 2, as an adaptive run's band
// beside its coarse region): the leaves are sized by the coarse kernel, and the halo of an
// evaluation must still hold every partner b of a rank's own a, |x_a - x_b| < h_a + h_b
// (exact: a set test, after every migration while the columns shear), while being smaller than
// the halo of every particle within the leaves' reach + skin (fill_deep).
TEST(Halo, HoldsEveryPairWhereTheKernelsAreFinerThanTheLeaves) {
  const int n = 40;
  const double dx = 0.01, L = n * dx;
  sph::ParticleSet<2> p = sheared_lattice(n, dx, 0.0);
  for (std::size_t a = 0; a < p.size(); ++a) {
    p.v[a] = {0.0, p.x[a][0]};  // the columns slide along y, across the ranks' boundary
    if (p.x[a][0] > 0.5 * L) p.h[a] = 6.0 * dx;
  }
  parallel::Domain<2> d(world(), {0.0, 0.0}, {L, L}, 2.0 * 6.0 * dx * 1.05, 0.1);
  d.distribute(p);
  const double dt = 0.3 * 1.5 * dx / L;
  sph::Rates<2> r;
  double tight = 0, deep = 0;
  for (int step = 0; step < 40; ++step) {
    r.dv.assign(p.n_real, sph::Vec<2>::Zero());
    r.dx = std::vector<sph::Vec<2>>(p.v.begin(), p.v.begin() + static_cast<long>(p.n_real));
    if (d.must_migrate(p, r, dt, 1000)) d.migrate(p);
    p.drop_ghosts();
    d.fill_deep(p);
    deep += static_cast<double>(p.n_halo);
    p.drop_ghosts();
    d.fill(p);
    tight += static_cast<double>(p.n_halo);
    const auto all = gather(p);
    std::set<std::uint64_t> here;
    for (std::size_t a = 0; a < p.size(); ++a) here.insert(p.id[a]);
    for (std::size_t a = 0; a < p.n_real; ++a)
      for (const auto& q : all)
        if (std::hypot(q.x - p.x[a][0], q.y - p.x[a][1]) < p.h[a] + q.h) {
          ASSERT_TRUE(here.count(q.id)) << "step " << step << ": partner " << q.id << " missing";
        }
    for (std::size_t a = 0; a < p.n_real; ++a) p.x[a] += dt * p.v[a];
  }
  tight = world().sum(tight);
  deep = world().sum(deep);
  if (world().distributed()) {
    EXPECT_GT(d.stats().migrations, 0);
    EXPECT_LT(tight, 0.75 * deep) << "the halo should follow the kernels, not the leaves";
  }
  std::printf("halo per fill: %.0f by the kernels, %.0f by the leaves\n", tight / 40, deep / 40);
}

// The same over a box periodic along both axes, the columns sliding along y through its
// end: on two ranks the curve splits the box across y, so the ranks meet directly and across
// the period, particles migrate both ways, and along x each rank is its own neighbour.
// After every fill the rank makes its periodic images (sph::make_ghosts, as a step does);
// every particle's image within reach of one of the rank's own must then be among its real,
// halo or image entries, at that image's position. Exact: positions are compared as the
// sums the images are made of (reach is far below L / 2, so one image of each is near).
TEST(Halo, HoldsEveryImageWithinReachAcrossPeriodicAxes) {
  const int n = 40;
  const double dx = 0.01, L = n * dx, h = 1.5 * dx, reach = 2.0 * h;
  sph::ParticleSet<2> p = sheared_lattice(n, dx, 0.0);
  for (std::size_t a = 0; a < p.size(); ++a) p.v[a] = {0.0, p.x[a][0]};
  const std::size_t total = p.size();
  sph::Boundaries<2> bc;
  bc.periodic = {{0, 0.0, L}, {1, 0.0, L}};
  parallel::Domain<2> d(world(), {0.0, 0.0}, {L, L}, reach * 1.05, 0.1, {}, {true, true});
  d.distribute(p);
  const double dt = 0.3 * h / L;
  auto nearest_image = [&](double u) { return u - L * std::floor(u / L + 0.5); };
  sph::Rates<2> r;
  bool through_the_end = false, across_the_period = false;
  for (int step = 0; step < 100; ++step) {
    r.dv.assign(p.n_real, sph::Vec<2>::Zero());
    r.dx = std::vector<sph::Vec<2>>(p.v.begin(), p.v.begin() + static_cast<long>(p.n_real));
    if (d.must_migrate(p, r, dt, 1000)) d.migrate(p);
    p.drop_ghosts();
    d.fill(p);
    for (std::size_t k = p.n_real; k < p.n_sources(); ++k)
      for (std::size_t a = 0; a < p.n_real && !across_the_period; ++a)
        across_the_period = std::abs(p.x[k][1] - p.x[a][1]) > 0.5 * L && std::abs(nearest_image(p.x[k][1] - p.x[a][1])) < reach;
    sph::make_ghosts(p, bc, reach);
    const auto all = gather(p);
    ASSERT_EQ(all.size(), total);
    std::set<std::uint64_t> ids;
    for (const auto& q : all) ids.insert(q.id);
    ASSERT_EQ(ids.size(), total) << "a particle is on two ranks, or lost";
    std::set<std::tuple<std::uint64_t, double, double>> held;
    for (std::size_t k = 0; k < p.size(); ++k) held.insert({p.id[k], p.x[k][0], p.x[k][1]});
    std::size_t missing = 0;
    for (std::size_t a = 0; a < p.n_real; ++a)
      for (const auto& q : all) {
        const double ux = nearest_image(q.x - p.x[a][0]), uy = nearest_image(q.y - p.x[a][1]);
        if (std::hypot(ux, uy) >= reach) continue;
        const double sx = std::round((p.x[a][0] + ux - q.x) / L) * L, sy = std::round((p.x[a][1] + uy - q.y) / L) * L;
        if (!held.count({q.id, q.x + sx, q.y + sy})) ++missing;
      }
    ASSERT_EQ(missing, 0u) << "step " << step;
    for (std::size_t a = 0; a < p.n_real; ++a) {
      p.x[a] += dt * p.v[a];
      if (p.x[a][1] >= L) {
        p.x[a][1] -= L;
        through_the_end = true;
      }
    }
  }
  EXPECT_TRUE(world().any(through_the_end)) << "the right columns should have slid through the box's end";
  if (world().distributed()) {
    EXPECT_TRUE(across_the_period) << "the ranks should meet across the period";
    EXPECT_GT(d.stats().migrations, 2);
  }
}

// The partition's balance: a lattice twice as dense in its left half (by weight: every
// particle 1) is split so that no rank carries more than the mean plus one leaf's weight.
TEST(Partition, BalancesTheParticlesPerLeaf) {
  sph::ParticleSet<2> p = sheared_lattice(60, 0.01, 0.0);
  const std::size_t n0 = p.size();
  p.resize(n0 + n0 / 2);
  p.n_real = p.size();
  for (std::size_t a = n0; a < p.size(); ++a) {  // the extra half: into the left half
    const std::size_t b = a - n0;
    p.x[a] = {0.3 * (static_cast<double>(b % 60) + 0.25) / 60.0, 0.6 * (static_cast<double>(b / 60) + 0.25) / 30.0};
    p.h[a] = 0.015;
    p.m[a] = 1e-4;
    p.rho[a] = 1;
  }
  parallel::Domain<2> d(world(), {0.0, 0.0}, {0.6, 0.6}, 0.0315, 0.1);
  d.distribute(p);
  const auto c = world();
  const double mine = static_cast<double>(p.n_real), mean = c.sum(mine) / c.size();
  // The heaviest leaf: at most (leaf / spacing)^2 particles of the denser half.
  const double leaf = d.partition().leaf_size();
  const double heaviest_leaf = std::pow(std::ceil(leaf / 0.005) + 1, 2);
  EXPECT_EQ(static_cast<std::size_t>(c.sum(mine)), n0 + n0 / 2);
  EXPECT_LE(c.max(mine) - mean, heaviest_leaf) << "leaf " << leaf;
}

// The split weighs cost, not count: on a uniform lattice whose lower half burns, whose
// next quarter moves and whose top quarter is at rest, every rank carries the mean weight to
// within the heaviest leaf's (its particles all burning, weight 2 each). On two ranks the
// counts then differ by the weights: the weight is 1800 x 2 + 900 + 900 x 0.4 = 4860, 2430
// a rank; the lower rank holds 1215 burning particles, the upper one the other 585, the
// moving and the resting ones, 2385 particles (1.33 x the mean). Split by count, no rank
// would hold more than the mean and one leaf (64), 1.04 x the mean.
TEST(Partition, WeighsParticlesByTheirCost) {
  const int n = 60;
  const double dx = 0.01;
  sph::ParticleSet<2> p = sheared_lattice(n, dx, 0.0);
  p.F.assign(p.size(), 0.0);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.x[a][1] < 0.3) p.F[a] = 0.5;
    else if (p.x[a][1] < 0.45) p.v[a] = {0.1, 0.0};
  }
  auto weight = [&](std::size_t a) { return p.F[a] > 0 ? 2.0 : p.v[a][0] != 0 ? 1.0 : 0.4; };
  parallel::Domain<2> d(world(), {0.0, 0.0}, {n * dx, n * dx}, 0.0315, 0.1, {0.4, 2.0});
  d.distribute(p);
  const auto c = world();
  double mine = 0;
  for (std::size_t a = 0; a < p.n_real; ++a) mine += weight(a);
  const double mean = c.sum(mine) / c.size();
  const double leaf = d.partition().leaf_size();
  const double heaviest_leaf = 2.0 * std::pow(std::ceil(leaf / dx) + 1, 2);
  EXPECT_EQ(c.sum(static_cast<double>(p.n_real)), n * n);
  EXPECT_LE(c.max(mine) - mean, heaviest_leaf) << "leaf " << leaf;
  if (c.size() == 2) {
    EXPECT_GT(c.max(static_cast<double>(p.n_real)), 1.2 * n * n / 2.0)
        << "the split should follow the weights, not the count";
  }
}

// A flyer run over the ranks against the same run on one process (every rank runs it).
template <int D>
struct Outcome {
  std::vector<std::vector<double>> P, F;
  double max_F = 0, front = 0, energy = 0, momentum = 0, mass = 0, burnt = 0;
  bool detonated = false;
  long steps = 0;
  std::size_t particles = 0, fewest_on_a_rank = 0;
};

// `share`: each rank builds only its share of the scene (as ignis run does).
template <int D>
Outcome<D> run(const deck::Deck& deck, parallel::Comm comm, bool decompose, bool share = false) {
  const RunConfig cfg = make_config(deck);
  ParallelSettings par = cfg.parallel;
  par.decompose_one_rank = decompose;
  const SceneShare part = share ? SceneShare{comm.rank(), comm.size()} : SceneShare{};
  Simulation<D> sim(make_scene<D>(cfg, part), cfg.sph, step_settings(cfg), cfg.reaction, comm, par);
  add_resolution_stage(sim, cfg, [](const std::string&) {});
  diagnostics::Gauges g(cfg.gauge_depths, cfg.gauge_interval, cfg.gauges_follow_material,
                        sim.scene().gauge_material);
  sim.start();
  g.sample(sim.particles(), 0.0, comm);
  while (sim.time() < cfg.t_end * (1 - 1e-12)) {
    sim.step(cfg.t_end);
    g.sample(sim.particles(), sim.time(), comm);
  }
  Outcome<D> o;
  o.P = g.pressures();
  o.F = g.burn_fractions();
  o.steps = sim.steps();
  if (sim.reaction()) {
    o.max_F = sim.reaction()->max_F();
    o.front = sim.reaction()->front().front();
    o.detonated = sim.reaction()->detonated();
  }
  const auto& p = sim.particles();
  for (std::size_t a = 0; a < p.n_real; ++a) {
    o.energy += p.m[a] * (p.e[a] + 0.5 * p.v[a].squaredNorm());
    o.momentum += p.m[a] * p.v[a][0];
    o.mass += p.m[a];
    if (!p.F.empty()) o.burnt += p.m[a] * p.F[a];
  }
  o.energy = comm.sum(o.energy);
  o.momentum = comm.sum(o.momentum);
  o.mass = comm.sum(o.mass);
  o.burnt = comm.sum(o.burnt);
  o.particles = sim.particles_total();
  o.fewest_on_a_rank = static_cast<std::size_t>(-comm.max(-static_cast<double>(p.n_real)));
  return o;
}

// Round-off only: the ranks sum the same pair terms in other orders (about 1e-16 of a
// term), which the run amplifies by the growth of perturbations in a shock over ~100 steps;
// measured 2e-15 of the peak in 2D. 1e-9 of the peak leaves that room and still fails for
// any missing neighbour (a halo particle short changes the peak by ~1e-3).
template <int D>
void expect_same(const Outcome<D>& a, const Outcome<D>& b) {
  ASSERT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.P.size(), b.P.size());
  double peak = 0;
  for (const auto& col : a.P)
    for (double x : col) peak = std::max(peak, std::isnan(x) ? 0.0 : x);
  ASSERT_GT(peak, 1.0);
  for (std::size_t g = 0; g < a.P.size(); ++g) {
    ASSERT_EQ(a.P[g].size(), b.P[g].size());
    for (std::size_t k = 0; k < a.P[g].size(); ++k) {
      EXPECT_NEAR(a.P[g][k], b.P[g][k], 1e-9 * peak) << "gauge " << g << " sample " << k;
      if (!a.F[g].empty()) {
        EXPECT_NEAR(a.F[g][k], b.F[g][k], 1e-9) << "gauge " << g << " sample " << k;
      }
    }
  }
  EXPECT_NEAR(a.max_F, b.max_F, 1e-9);
  EXPECT_EQ(a.front, b.front);  // a particle's initial depth: exact
  EXPECT_EQ(a.detonated, b.detonated);
  EXPECT_NEAR(a.energy, b.energy, 1e-12 * std::abs(a.energy));
  EXPECT_NEAR(a.momentum, b.momentum, 1e-12 * std::abs(a.momentum));
  EXPECT_NEAR(a.mass, b.mass, 1e-12 * a.mass);
  EXPECT_NEAR(a.burnt, b.burnt, 1e-9 * a.mass);
  EXPECT_EQ(a.particles, b.particles);
}

const char* kFlyer2D = R"(
threads = 1
[scene]
kind = "flyer_2d"
[domain]
symmetry = "half"
[flyer]
thickness_um = 75.0
width_um = 300.0
velocity_km_s = 3.0
strength = "kapton_dupont"
[pellet]
length_mm = 0.5
width_mm = 0.6
[resolution]
d_over_dx = 5
mode = "standard"
[reaction]
enabled = true
[time]
end_us = 0.08
[gauges]
positions_mm = [0.02, 0.1, 0.2]
[output]
snapshots = false
)";

TEST(DistributedRun, TwoDimensionalFlyerGivesTheSerialGaugesBurnAndConservation) {
  const auto deck = deck::Deck::parse(kFlyer2D, "distributed_2d");
  const auto serial = run<2>(deck, {}, false);
  expect_same(serial, run<2>(deck, world(), true));
  expect_same(serial, run<2>(deck, world(), true, true));  // no rank built the whole scene
}

TEST(DistributedRun, ThreeDimensionalFlyerGivesTheSerialGauges) {
  const auto deck = deck::Deck::parse(kFlyer2D, "distributed_3d",
                                      {"scene.kind=flyer_3d", "domain.symmetry=quarter", "pellet.width_mm=0.3",
                                       "pellet.length_mm=0.2", "flyer.width_um=150", "resolution.d_over_dx=3",
                                       "time.end_us=0.03", "gauges.positions_mm=[0.02, 0.1]"});
  const auto serial = run<3>(deck, {}, false);
  expect_same(serial, run<3>(deck, world(), true, true));
}

// A resolution mode's 2D flyer run over the ranks (each rank building its share of the
// scene) against the same run on one process, with both ranks holding particles to the end
// (a rank without any would leave the regularisations' rank boundaries untested).
void expect_mode_over_ranks(const char* name, const std::vector<std::string>& sets) {
  const auto deck = deck::Deck::parse(kFlyer2D, name, sets);
  const auto serial = run<2>(deck, {}, false);
  const auto ranks = run<2>(deck, world(), true, true);
  expect_same(serial, ranks);
  EXPECT_GT(ranks.fewest_on_a_rank, 0u) << "a rank without particles";
}

// Mode ahead over the ranks: every rank builds the same forest and re-zones its own share,
// the sites near a rank boundary from its halo's old particles too. A regularisation every 10
// steps (21 of them: 1 262 particles after the first, 3 350 at the end, the pellet refined
// ahead of the shock) gives the serial run's gauges, burn, particle count and totals, with
// both ranks holding particles to the end: a share weighed twice or missed would change the
// mass by a particle's (3e-4 of it) and the gauges by far more.
TEST(DistributedRun, AdaptiveRunGivesTheSerialGaugesBurnAndConservation) {
  expect_mode_over_ranks("distributed_ahead",
                         {"resolution.mode=ahead", "resolution.d_over_dx=8", "pellet.width_mm=1.2",
                          "resolution.base_d_over_dx=4", "resolution.regularise_every=10"});
}

// Mode uniform (section 6.1.1's b) over the ranks: every rank places the same lattice and
// keeps its own sites, shocked and burning material remapped every 20 steps (5 times).
TEST(DistributedRun, RegularisedRunGivesTheSerialGaugesBurnAndConservation) {
  expect_mode_over_ranks("distributed_uniform",
                         {"resolution.mode=uniform", "resolution.regularise_every=20"});
}

// Mode zoned (section 6.1.1's c) over the ranks: one re-zoning before the first step, fine
// in a zone twice the flyer's width across and coarse outside, each rank keeping its sites.
TEST(DistributedRun, ZonedRunGivesTheSerialGaugesBurnAndConservation) {
  expect_mode_over_ranks("distributed_zoned",
                         {"resolution.mode=zoned", "resolution.d_over_dx=8", "pellet.width_mm=1.2",
                          "resolution.base_d_over_dx=4"});
}

// Mode grid (section 6.1.1's d) over the ranks: every particle remapped every 20 steps (9
// times after the start) on leaves whose spacing the PETSc h field gives, solved over the
// same ranks.
TEST(DistributedRun, GridRegularisedRunGivesTheSerialGaugesBurnAndConservation) {
  expect_mode_over_ranks("distributed_grid",
                         {"resolution.mode=grid", "resolution.d_over_dx=8", "pellet.width_mm=1.2",
                          "resolution.base_d_over_dx=4", "resolution.regularise_every=20"});
}

// A 40 x 30 lattice of leaves with volumes in [0.5, 1.5], a band of targets below h_min
// (raised to it) and coarser ones elsewhere, face weights in [0.6, 1.4]; `capped` adds a
// previous field, which makes lower bounds active too.
coupling::HFieldProblem banded_lattice(bool capped) {
  constexpr std::size_t nx = 40, ny = 30;
  coupling::HFieldProblem q;
  q.h_min = 1e-3;
  q.lambda = 3.0;
  for (std::size_t i = 0; i < nx * ny; ++i) {
    const double s = std::sin(static_cast<double>(i));
    q.volume.push_back(1.0 + 0.5 * s);
    const std::size_t x = i % nx;
    q.h_target.push_back(x >= 12 && x < 14 ? q.h_min * (0.6 + 0.3 * s) : q.h_min * (1.0 + 3.5 * (1.0 + std::sin(0.7 * i))));
    if (capped) q.h_previous.push_back(q.h_min * (2.0 + std::cos(1.3 * i)));
    if (x + 1 < nx) q.faces.emplace_back(i, i + 1);
    if (i + nx < nx * ny) q.faces.emplace_back(i, i + nx);
  }
  for (std::size_t k = 0; k < q.faces.size(); ++k) q.face_weight.push_back(1.0 + 0.4 * std::cos(static_cast<double>(k)));
  return q;
}

// The h field solved over the ranks against the same problem solved on this rank alone.
// Each solve stops at a projected gradient of 2-norm <= 1e-9 sqrt(n) = 3.5e-8, and J's
// Hessian is at least 2 min V / mean V >= 1 on every direction, so each QP solution lies
// within 3.5e-8 of the exact one in ln h: the two within 1e-7. The limiting pass (a minimum
// over paths of u_j + hops ln g) moves no leaf's ln h by more than the largest difference
// it is given, so h agrees within 1e-7 relative too. Every rank must return the same field.
TEST(HFieldOverRanks, GivesTheSerialFieldOnEveryRank) {
  const parallel::Comm comm = world();
  for (bool capped : {false, true}) {
    const coupling::HFieldProblem q = banded_lattice(capped);
    const coupling::HFieldResult alone = coupling::solve_h_field(q);
    const coupling::HFieldResult over = coupling::solve_h_field(q, {}, comm);
    ASSERT_TRUE(alone.report.converged) << alone.report.tao_reason_name;
    ASSERT_TRUE(over.report.converged) << over.report.tao_reason_name;
    EXPECT_LE(over.report.projected_gradient_max, 1e-9 * std::sqrt(static_cast<double>(q.volume.size())));
    EXPECT_GT(over.report.raised_targets, 0u);
    // J is flat at its minimum: within 1e-7 in ln h, J agrees to ~1e-14 of itself.
    EXPECT_NEAR(over.report.objective, alone.report.objective, 1e-10 * alone.report.objective);
    EXPECT_GT(alone.report.objective, 0.0);
    const std::size_t n = q.volume.size();
    std::vector<double> lowest = over.h, highest = over.h;
    comm.min(lowest);
    comm.max(highest);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(lowest[i], highest[i]) << "leaf " << i << ": the ranks' fields differ";
      EXPECT_NEAR(over.report.u_qp[i], alone.report.u_qp[i], 1e-7) << "leaf " << i << (capped ? " (capped)" : "");
      EXPECT_NEAR(over.h[i] / alone.h[i], 1.0, 1e-7) << "leaf " << i;
      EXPECT_GE(over.h[i], q.h_min);
      EXPECT_LE(over.h[i], std::max(q.h_target[i], q.h_min));
    }
    for (const auto& [i, j] : q.faces) {
      EXPECT_LE(over.h[j], q.g * over.h[i] * (1 + 1e-12)) << "face " << i << "-" << j;
      EXPECT_LE(over.h[i], q.g * over.h[j] * (1 + 1e-12)) << "face " << i << "-" << j;
    }
  }
}

// The flyer and pellet as a periodic slice, 1.2 mm along y and 0.375 mm along x: the curve
// splits it across y, so the ranks meet directly and across the period. A missing image
// would free the slice's sides, whose density falls by a third and whose gauges move by
// far more than the tolerance.
TEST(DistributedRun, PeriodicSliceGivesTheSerialGaugesBurnAndConservation) {
  const auto deck = deck::Deck::parse(kFlyer2D, "distributed_periodic",
                                      {"domain.transverse=periodic", "domain.symmetry=full", "pellet.width_mm=1.2",
                                       "pellet.length_mm=0.3", "flyer.width_um=1200", "time.end_us=0.05"});
  const auto serial = run<2>(deck, {}, false);
  expect_same(serial, run<2>(deck, world(), true, true));
}

// Every rank's real particles by id: position, velocity, energy and density.
template <int D>
std::map<std::uint64_t, std::array<double, 2 * D + 2>> state_by_id(const Simulation<D>& sim) {
  const auto& p = sim.particles();
  std::vector<double> mine;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    mine.push_back(static_cast<double>(p.id[a]));
    for (int k = 0; k < D; ++k) mine.push_back(p.x[a][k]);
    for (int k = 0; k < D; ++k) mine.push_back(p.v[a][k]);
    mine.push_back(p.e[a]);
    mine.push_back(p.rho[a]);
  }
  const auto& c = sim.comm();
  std::vector<double> all = mine;
  if (c.distributed()) {
    int n = static_cast<int>(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(c.size())), at(static_cast<std::size_t>(c.size()) + 1, 0);
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, c.get());
    for (int r = 0; r < c.size(); ++r) at[r + 1] = at[r] + counts[r];
    all.resize(static_cast<std::size_t>(at[c.size()]));
    MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), at.data(), MPI_DOUBLE, c.get());
  }
  std::map<std::uint64_t, std::array<double, 2 * D + 2>> out;
  for (std::size_t i = 0; i < all.size(); i += 2 * D + 3) {
    std::array<double, 2 * D + 2> s{};
    for (int k = 0; k < 2 * D + 2; ++k) s[k] = all[i + 1 + k];
    out[static_cast<std::uint64_t>(all[i])] = s;
  }
  return out;
}

// Sedov's blast in the periodic box [-0.5, 0.5]^3 on a 20^3 lattice, over the ranks against
// one process: the box is 2 x 2 x 2 leaves (of at least the kernel's reach and two skins,
// 0.3), the curve splits it across z, so the ranks meet directly and across the
// period, and along x and y each is its own neighbour. Every particle's position, velocity,
// energy and density to 1e-9 of their scales (round-off, as in expect_same); a missing
// image would leave a face particle a quarter of its density short.
TEST(DistributedRun, PeriodicBoxGivesTheSerialState) {
  const auto deck = deck::Deck::parse(R"(
threads = 1
[scene]
kind = "sedov_3d"
[gas]
dx = 0.05
domain = "box"
[resolution]
h_over_dx = 1.45
h_max_ratio = 4
[sph]
skip_rest = false
[time]
end_us = 0.01
first_dt_us = 1e-6
dt_growth = 1.1
[output]
snapshots = false
)", "distributed_periodic_box");
  const RunConfig cfg = make_config(deck);
  auto run_on = [&](parallel::Comm c) {
    ParallelSettings par = cfg.parallel;
    par.decompose_one_rank = c.get() == MPI_COMM_WORLD;
    const SceneShare part = par.decompose_one_rank ? SceneShare{c.rank(), c.size()} : SceneShare{};
    Simulation<3> sim(make_scene<3>(cfg, part), cfg.sph, step_settings(cfg), cfg.reaction, c, par);
    sim.run_until(cfg.t_end);
    return std::make_pair(sim.steps(), state_by_id(sim));
  };
  const auto [steps_1, serial] = run_on({});
  const auto [steps_n, ranks] = run_on(world());
  EXPECT_EQ(steps_1, steps_n);
  ASSERT_EQ(serial.size(), ranks.size());
  std::array<double, 8> scale{};
  for (const auto& [id, s] : serial)
    for (int k = 0; k < 8; ++k) scale[k] = std::max(scale[k], std::abs(s[k]));
  for (const auto& [id, s] : serial) {
    const auto& t = ranks.at(id);
    for (int k = 0; k < 8; ++k) ASSERT_NEAR(s[k], t[k], 1e-9 * scale[k]) << "id " << id << " entry " << k;
  }
}

// A checkpoint of a run over the ranks, taken halfway, continued on as many ranks and on
// one. On as many ranks each rank takes its exact state back (particles, workspace, the
// split and the halo's plans), and the continued run is the uninterrupted one bit for bit.
// On one process without a decomposition the particles are read as shares and evaluated
// anew at their recorded state in another order: to round-off, 1e-9 of the flyer's speed
// and of the state's scale (a lost or stale field, a rate or a burn fraction, moves them by
// 1e-4 or more).
TEST(DistributedRun, RestartsOnAnyRankCountFromACheckpointOfAnother) {
  const auto deck = deck::Deck::parse(kFlyer2D, "distributed_restart", {"time.end_us=0.04"});
  const RunConfig cfg = make_config(deck);
  // On one process the continued run is serial (no decomposition at all).
  auto make = [&](parallel::Comm c) {
    ParallelSettings par = cfg.parallel;
    par.decompose_one_rank = c.get() == MPI_COMM_WORLD;
    return Simulation<2>(make_scene<2>(cfg), cfg.sph, step_settings(cfg), cfg.reaction, c, par);
  };
  Simulation<2> a = make(world());
  a.run_until(0.5 * cfg.t_end);
  std::string dir;
  if (world().root()) {
    dir = test::fresh_dir("distributed_restart");
    std::filesystem::create_directories(dir);
  }
  dir = world().broadcast(dir, 0);
  a.write_checkpoint_particles(dir);  // a serial run writes none: its archive holds them
  io::Archive saved = io::Archive::saving();
  if (world().root()) a.archive(saved);
  const std::string bytes = world().broadcast(saved.bytes(), 0);
  a.run_until(cfg.t_end);
  const auto expected = state_by_id(a);
  for (parallel::Comm c : {world(), parallel::Comm{}}) {
    Simulation<2> b = make(c);
    b.set_checkpoint_directory(dir);
    io::Archive load = io::Archive::loading(bytes);
    b.archive(load);
    EXPECT_EQ(b.time(), 0.5 * cfg.t_end);
    b.run_until(cfg.t_end);
    EXPECT_EQ(b.steps(), a.steps());
    const auto got = state_by_id(b);
    ASSERT_EQ(got.size(), expected.size());
    // On as many ranks as wrote it, bit for bit; else to round-off.
    const bool same_ranks = c.get() == MPI_COMM_WORLD;
    for (const auto& [id, s] : expected) {
      const auto& t = got.at(id);
      for (int k = 0; k < 5; ++k) {
        if (same_ranks) ASSERT_EQ(s[k], t[k]) << "id " << id << " entry " << k;
        else EXPECT_NEAR(s[k], t[k], 1e-9 * (k < 2 ? 1.0 : 3.0)) << "id " << id << " entry " << k;
      }
    }
    if (same_ranks) {
      EXPECT_EQ(b.decomposition()->stats().migrations, a.decomposition()->stats().migrations);
    }
  }
}

}  // namespace
}  // namespace ignis

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  // Registered first, so it runs last: after sc's and PETSc's finalisation (BUILD-NOTES).
  std::atexit([] { MPI_Finalize(); });
  ::testing::InitGoogleTest(&argc, argv);
  omp_set_num_threads(1);  // two ranks on two cores: OpenMP's threads would only wait for each other
  const int failed = RUN_ALL_TESTS();
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return any;
}
