// The neighbour search against brute force (variable h, mirror and periodic ghosts), the
// ghost images, and the independence of the rates from the number of threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <set>

#include "particles/time_step.hpp"

namespace {

using namespace ignis::sph;

// Random particles in the unit box with h between h0 and 4 h0 (smooth in x, as adaptive
// resolution will make it), their ghosts per bc.
template <int D>
ParticleSet<D> random_set(std::size_t n, double h0, const Boundaries<D>& bc, unsigned seed) {
  ParticleSet<D> p;
  p.resize(n);
  p.n_real = n;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t a = 0; a < n; ++a) {
    for (int k = 0; k < D; ++k) p.x[a][k] = u(rng);
    p.h[a] = h0 * (1.0 + 3.0 * p.x[a][0]);
    p.v[a] = Vec<D>::Random();
    p.rho[a] = 1.0 + 0.1 * u(rng);
    p.m[a] = 1.0 / n;
    p.e[a] = 1.0 + u(rng);
    p.P[a] = 1.0 + u(rng);
    p.c[a] = 1.0;
  }
  double h_max = 0;
  for (double h : p.h) h_max = std::max(h_max, h);
  make_ghosts(p, bc, 2.0 * h_max);
  return p;
}

template <int D>
void expect_same_as_brute_force(const ParticleSet<D>& p) {
  NeighbourSearch<D> s;
  NeighbourList nl;
  build_neighbours(p, s, nl);
  ASSERT_EQ(nl.particles(), p.n_real);
  for (std::size_t a = 0; a < p.n_real; ++a) {
    std::set<std::uint32_t> expected, found(nl.index.begin() + nl.offset[a],
                                            nl.index.begin() + nl.offset[a + 1]);
    for (std::size_t b = 0; b < p.size(); ++b)
      if (b != a && (p.x[a] - p.x[b]).norm() < p.h[a] + p.h[b]) expected.insert(b);
    ASSERT_EQ(found, expected) << "particle " << a;
    ASSERT_EQ(found.size(), nl.offset[a + 1] - nl.offset[a]) << "duplicates at " << a;
  }
}

TEST(Neighbours, MatchBruteForceWithVariableSmoothingLength2D) {
  Boundaries<2> bc;
  bc.mirror_axes = {1};
  bc.periodic = {{0, 0.0, 1.0}};
  expect_same_as_brute_force(random_set<2>(1500, 0.01, bc, 1));
}

TEST(Neighbours, MatchBruteForceWithVariableSmoothingLength3D) {
  Boundaries<3> bc;
  bc.mirror_axes = {1, 2};  // a quarter domain: corner ghosts too
  expect_same_as_brute_force(random_set<3>(2000, 0.03, bc, 2));
}

TEST(Neighbours, MatchBruteForce1D) { expect_same_as_brute_force(random_set<1>(500, 0.002, {}, 3)); }

TEST(Ghosts, MirrorImagesFlipPositionVelocityAndShear) {
  ParticleSet<3> p;
  p.resize(1);
  p.n_real = 1;
  p.enable_strength();
  p.x[0] = Vec<3>(0.3, 0.01, 0.02);
  p.v[0] = Vec<3>(1.0, 2.0, 3.0);
  p.S[0] << 1, 4, 5, 4, 2, 6, 5, 6, -3;
  p.h[0] = 0.1;
  Boundaries<3> bc;
  bc.mirror_axes = {1, 2};
  make_ghosts(p, bc, 0.2);
  ASSERT_EQ(p.n_ghost(), 3u);  // the y mirror, the z mirror, and the corner image
  for (std::size_t k = 1; k < p.size(); ++k) {
    const Vec<3> f = p.image[k - 1].flip;
    EXPECT_EQ(p.x[k], Vec<3>(0.3, 0.01 * f[1], 0.02 * f[2]));
    EXPECT_EQ(p.v[k], Vec<3>(1.0, 2.0 * f[1], 3.0 * f[2]));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_EQ(p.S[k](i, j), p.S[0](i, j) * f[i] * f[j]);
  }
}

TEST(Ghosts, PeriodicImagesShiftByThePeriod) {
  ParticleSet<2> p;
  p.resize(2);
  p.n_real = 2;
  p.x[0] = Vec<2>(0.5, 0.05);
  p.x[1] = Vec<2>(0.5, 0.5);
  Boundaries<2> bc;
  bc.periodic = {{1, 0.0, 1.0}};
  make_ghosts(p, bc, 0.1);
  ASSERT_EQ(p.n_ghost(), 1u);
  EXPECT_EQ(p.origin[0], 0u);
  EXPECT_DOUBLE_EQ(p.x[2][1], 1.05);
  bc.periodic = {{1, 0.0, 0.15}};
  EXPECT_THROW(make_ghosts(p, bc, 0.1), std::runtime_error);  // would need second images
}

TEST(Ghosts, ParticlesCrossingASymmetryPlaneAreReflected) {
  ParticleSet<2> p;
  p.resize(2);
  p.n_real = 2;
  p.x[0] = Vec<2>(0.5, -0.01);
  p.v[0] = Vec<2>(1.0, -2.0);
  p.x[1] = Vec<2>(1.2, 0.3);  // leaves the periodic strip [0, 1) along x
  Rates<2> r;
  r.resize(2, 2, 0, false);
  r.dv[0] = Vec<2>(3.0, -4.0);
  Boundaries<2> bc;
  bc.mirror_axes = {1};
  bc.periodic = {{0, 0.0, 1.0}};
  apply_boundaries(p, r, bc);
  EXPECT_EQ(p.x[0], Vec<2>(0.5, 0.01));
  EXPECT_EQ(p.v[0], Vec<2>(1.0, 2.0));
  EXPECT_EQ(r.dv[0], Vec<2>(3.0, 4.0));
  EXPECT_DOUBLE_EQ(p.x[1][0], 0.2);
}

// Rates are sums each particle gathers in a fixed order: bitwise the same on any number of
// threads.
TEST(Rates, IndependentOfTheThreadCount) {
  Boundaries<2> bc;
  bc.mirror_axes = {1};
  ParticleSet<2> p = random_set<2>(3000, 0.01, bc, 4);
  p.alpha.assign(p.size(), 0.5);
  p.lambda.assign(p.size(), 0.5);
  SphParams prm;
  prm.materials.resize(1);  // one material, no strength, no core (no rest state)
  auto rates_on = [&](int threads) {
    omp_set_num_threads(threads);
    NeighbourSearch<2> s;
    NeighbourList nl;
    build_neighbours(p, s, nl);
    Rates<2> r;
    compute_rates(p, nl, prm, r);
    return r;
  };
  const Rates<2> one = rates_on(1), two = rates_on(2);
  for (std::size_t a = 0; a < p.n_real; ++a) {
    ASSERT_EQ(one.dv[a], two.dv[a]);
    ASSERT_EQ(one.de[a], two.de[a]);
    ASSERT_EQ(one.dlnrho[a], two.dlnrho[a]);
  }
}

// Every pair's two entries are exact negatives: momentum is conserved to round-off.
TEST(Rates, PairForcesAreAntisymmetric) {
  ParticleSet<3> p = random_set<3>(800, 0.05, {}, 5);
  p.alpha.assign(p.size(), 1.0);
  p.lambda.assign(p.size(), 1.0);
  NeighbourSearch<3> s;
  NeighbourList nl;
  build_neighbours(p, s, nl);
  Rates<3> r;
  SphParams prm;
  prm.materials.resize(1);  // random positions: many pairs inside the contact core
  prm.materials[0].rest_sound_speed = 1.0;
  prm.materials[0].rest_density = 1.0;
  compute_rates(p, nl, prm, r);
  Vec<3> momentum = Vec<3>::Zero(), scale = Vec<3>::Zero();
  for (std::size_t a = 0; a < p.n_real; ++a) {
    momentum += p.m[a] * r.dv[a];
    scale += (p.m[a] * r.dv[a]).cwiseAbs();
  }
  EXPECT_LT(momentum.norm(), 1e-13 * scale.norm());
}

}  // namespace

// With the moment correction (SphParams::moment_correction) the continuity equation's
// divergence of a linear velocity field v = k x on a uniform 1D lattice is exact, k, to
// round-off; without it it is the lattice moment times k (255/256 at h = 2 dx). The
// lattice's ends are left out (they see half a kernel).
TEST(Rates, MomentCorrectionMakesTheDivergenceOfALinearFlowExact1D) {
  const std::size_t n = 200;
  const double dx = 0.005, k = 0.7;
  ParticleSet<1> p;
  p.resize(n);
  p.n_real = n;
  for (std::size_t a = 0; a < n; ++a) {
    p.x[a][0] = (static_cast<double>(a) + 0.5) * dx;
    p.v[a][0] = k * p.x[a][0];
    p.rho[a] = 1.6;
    p.m[a] = 1.6 * dx;
    p.h[a] = 2.0 * dx;
    p.e[a] = 1.0;
    p.P[a] = 1.0;
    p.c[a] = 1.0;
  }
  SphParams prm;
  prm.materials.resize(1);
  NeighbourSearch<1> s;
  NeighbourList nl;
  build_neighbours(p, s, nl);
  for (bool corrected : {false, true}) {
    prm.moment_correction = corrected;
    Rates<1> r;
    compute_rates(p, nl, prm, r);
    const double expected = corrected ? -k : -k * 255.0 / 256.0;  // d ln rho / dt = -div v
    for (std::size_t a = 10; a + 10 < n; ++a)
      ASSERT_NEAR(r.dlnrho[a], expected, 1e-12) << "particle " << a << (corrected ? ", corrected" : "");
  }
}

// A 1D lattice with a seam of resolution: spacing dx below x = 0, 2 dx above, h = 1.5 times
// each particle's own spacing, rho = 1.6 everywhere, v = k x. The continuity equation's
// divergence against the exact k, from a sum over the same lattice (/usr/bin/python3 with
// the Wendland kernel, bench/RESULTS.md): with the lattice's moment 1.09, 1.20, 1.03 on the
// three fine particles next to the seam and 0.95, 0.88 on the two coarse ones; by sides
// (SphParams::moment_by_side) 1.04, 1.07, 0.97 and 0.97, 0.94. Away from the seam both are
// exact to round-off, and by sides the pair forces stay exact negatives.
TEST(Rates, ByItsSidesTheDivergenceAcrossASeamOfResolutionIsCloser1D) {
  const double dx = 0.005, k = 0.7;
  ParticleSet<1> p;
  for (int i = -40; i < 60; ++i) {
    const bool fine = i < 0;
    const double x = fine ? (i + 0.5) * dx : (2 * i + 1.0) * dx;
    const double spacing = fine ? dx : 2 * dx;
    const std::size_t a = p.size();
    p.resize(a + 1);
    p.x[a][0] = x;
    p.v[a][0] = k * x;
    p.rho[a] = 1.6;
    p.m[a] = 1.6 * spacing;
    p.h[a] = 1.5 * spacing;
    p.e[a] = 1.0;
    p.P[a] = 1.0 + x;  // a pressure gradient, so that the forces do not cancel by symmetry
    p.c[a] = 1.0;
  }
  p.n_real = p.size();
  SphParams prm;
  prm.materials.resize(1);
  NeighbourSearch<1> s;
  NeighbourList nl;
  build_neighbours(p, s, nl);
  auto divergence = [&](bool by_side) {
    prm.moment_by_side = by_side;
    Rates<1> r;
    compute_rates(p, nl, prm, r);
    std::vector<double> d(p.n_real);
    for (std::size_t a = 0; a < p.n_real; ++a) d[a] = -r.dlnrho[a] / k;
    double momentum = 0, scale = 0;
    for (std::size_t a = 0; a < p.n_real; ++a) {
      momentum += p.m[a] * r.dv[a][0];
      scale += std::abs(p.m[a] * r.dv[a][0]);
    }
    EXPECT_LT(std::abs(momentum), 1e-13 * scale) << (by_side ? "by sides" : "lattice");
    return d;
  };
  const auto lattice = divergence(false), sides = divergence(true);
  // Particles 37, 38, 39 are the fine ones next to the seam, 40 and 41 the coarse ones.
  const double expected_lattice[] = {1.0896, 1.1991, 1.0341, 0.9499, 0.8781};
  const double expected_sides[] = {1.0448, 1.0742, 0.9713, 0.9671, 0.9376};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(lattice[37 + i], expected_lattice[i], 1e-4) << "particle " << 37 + i;
    EXPECT_NEAR(sides[37 + i], expected_sides[i], 1e-4) << "particle " << 37 + i;
  }
  for (std::size_t a : {10u, 30u, 50u, 80u}) {
    EXPECT_NEAR(lattice[a], 1.0, 1e-12) << "particle " << a;
    EXPECT_NEAR(sides[a], 1.0, 1e-12) << "particle " << a;
  }
}
