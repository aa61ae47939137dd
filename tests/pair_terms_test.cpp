// The pure pair terms (particles/pair_terms.hpp, and the viscosity of dissipation.hpp):
// swapping a and b (r_ab -> -r_ab, v_ab -> -v_ab, the particle values swapped) negates the
// force-like terms exactly, so momentum is conserved to round-off; the heating, density,
// conduction, XSPH and velocity-gradient terms share a pair as they should; and hand-derived
// values of the pressure, viscosity, strength, contact-core and velocity-gradient terms. Also
// the loop's choice of the optional terms (rates.hpp, with_pair_terms).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "particles/pair_terms.hpp"
#include "particles/rates.hpp"

namespace {

using namespace ignis::sph;

// One particle's values as the pair loop reads them.
template <int D>
struct Particle {
  Vec<D> x, v;
  double h, m, rho, P, c, alpha, lambda, e, spacing, C;
  Tensor<D> S_over_rho2, R;
  double P_over_rho2() const { return P / (rho * rho); }
  double volume() const { return m / rho; }
};

// The plain values of pair a-b, made as pair_loop makes them.
template <int D>
struct PairValues {
  Vec<D> rab, vab;
  double r2, dist, inv_dist, h_ab, W, F, vdotr, inv_rho_ab, c_ab, alpha_ab, lambda_ab, de_ab;
};

template <int D>
PairValues<D> pair_values(const Particle<D>& a, const Particle<D>& b) {
  PairValues<D> q;
  q.rab = a.x - b.x;
  q.vab = a.v - b.v;
  q.r2 = q.rab.squaredNorm();
  q.dist = std::sqrt(q.r2);
  q.inv_dist = 1.0 / q.dist;
  q.h_ab = 0.5 * (a.h + b.h);
  const auto [W, F] = Wendland<D>::value_and_gradient(q.dist, q.h_ab);
  q.W = W;
  q.F = F;
  q.vdotr = q.vab.dot(q.rab);
  q.inv_rho_ab = 1.0 / (0.5 * (a.rho + b.rho));
  q.c_ab = 0.5 * (a.c + b.c);
  q.alpha_ab = 0.5 * (a.alpha + b.alpha);
  q.lambda_ab = 0.5 * (a.lambda + b.lambda);
  q.de_ab = a.e - b.e;
  return q;
}

template <int D>
Tensor<D> random_symmetric(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Tensor<D> t;
  for (int i = 0; i < D; ++i)
    for (int j = 0; j <= i; ++j) t(i, j) = t(j, i) = u(rng);
  return t;
}

// A particle near the origin with every value random (within the kernel's reach of another).
template <int D>
Particle<D> random_particle(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 2.0);
  Particle<D> p;
  for (int i = 0; i < D; ++i) {
    p.x[i] = 0.4 * u(rng);
    p.v[i] = u(rng);
  }
  p.h = pos(rng);
  p.m = pos(rng);
  p.rho = pos(rng);
  p.P = u(rng);  // either sign: tension too
  p.c = pos(rng);
  p.alpha = pos(rng);
  p.lambda = pos(rng);
  p.e = 3.0 * u(rng);
  p.spacing = pos(rng);
  p.C = pos(rng);
  p.S_over_rho2 = random_symmetric<D>(rng, 1.0);
  p.R = random_symmetric<D>(rng, 0.3);
  return p;
}

// The parts of g_ab, each on its own.
template <int D>
struct Forces {
  Vec<D> pressure, viscous, strength, core, tensile;
};

template <int D>
Forces<D> forces(const Particle<D>& a, const Particle<D>& b, bool coupled, double eps) {
  const PairValues<D> q = pair_values(a, b);
  const double Pi = viscosity(q.alpha_ab, 2.0, q.c_ab, q.inv_rho_ab, q.h_ab, q.vdotr, q.r2, eps);
  const double inv_W_ref = pair::tensile_reference<D>(1.5);
  return {pair::pressure_force<D>(a.P_over_rho2(), b.P_over_rho2(), 0.0, q.F, q.rab, coupled),
          pair::pressure_force<D>(a.P_over_rho2(), b.P_over_rho2(), Pi, q.F, q.rab, coupled),
          pair::strength_force<D>(a.S_over_rho2, b.S_over_rho2, q.F, q.rab),
          pair::contact_core_force<D>(q.rab, q.dist, 0.5, a.spacing, b.spacing, a.m, b.m, a.C, b.C),
          pair::tensile_force<D>(q.W, q.h_ab, inv_W_ref, 4.0, q.F, a.R, b.R, q.rab)};
}

template <int D>
void expect_negated(const Vec<D>& ab, const Vec<D>& ba, const char* what, int trial) {
  for (int i = 0; i < D; ++i)
    EXPECT_EQ(ba[i], -ab[i]) << what << ", D = " << D << ", trial " << trial << ", component " << i;
}

template <int D>
bool any_nonzero(const Vec<D>& v) {
  return (v.array() != 0.0).any();
}

template <int D>
void force_terms_are_antisymmetric() {
  std::mt19937 rng(11 + D);
  int live_core = 0, live_viscous = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Particle<D> a = random_particle<D>(rng), b = random_particle<D>(rng);
    if (trial % 2) b.spacing = 4.0;  // reach the core (r_core = s_ab / 2) in half the trials
    for (bool coupled : {true, false}) {
      const Forces<D> ab = forces(a, b, coupled, 0.1), ba = forces(b, a, coupled, 0.1);
      expect_negated<D>(ab.pressure, ba.pressure, "pressure", trial);
      expect_negated<D>(ab.viscous, ba.viscous, "pressure + viscosity", trial);
      expect_negated<D>(ab.strength, ba.strength, "strength", trial);
      expect_negated<D>(ab.core, ba.core, "contact core", trial);
      expect_negated<D>(ab.tensile, ba.tensile, "tensile correction", trial);
      live_core += any_nonzero<D>(ab.core);
      live_viscous += any_nonzero<D>(ab.viscous - ab.pressure);
      // The acceleration of a from b is m_b g_ab, of b from a m_a g_ba: their momenta cancel.
      const Vec<D> g_ab = ab.viscous + ab.strength + ab.core + ab.tensile;
      const Vec<D> g_ba = ba.viscous + ba.strength + ba.core + ba.tensile;
      const Vec<D> momentum = a.m * (b.m * g_ab) + b.m * (a.m * g_ba);
      EXPECT_LE(momentum.norm(), 1e-14 * a.m * b.m * g_ab.norm()) << "D = " << D;
    }
  }
  EXPECT_GT(live_core, 100) << "the trials should reach into the core";
  EXPECT_GT(live_viscous, 100) << "the trials should include approaching pairs";
}

TEST(PairTerms, ForceTermsAreAntisymmetric) {
  force_terms_are_antisymmetric<1>();
  force_terms_are_antisymmetric<2>();
  force_terms_are_antisymmetric<3>();
}

// g_ab = -(P_a / rho_a^2 + P_b / rho_b^2 + Pi_ab) F r_ab, and max(P, 0) across contact.
TEST(PairTerms, PressureForceByHand) {
  const Vec<2> rab(1.0, -2.0);
  const double F = -4.0, Pi = 0.5;
  // Coupled: -(2 + 3 + 0.5) (-4) = 22 along r_ab: a is pushed away from b.
  const Vec<2> g = pair::pressure_force<2>(2.0, 3.0, Pi, F, rab, true);
  EXPECT_EQ(g, Vec<2>(22.0, -44.0));
  // a in tension (-2): it pulls b when coupled, -(-2 + 3 + 0.5) (-4) = 6 ...
  EXPECT_EQ(pair::pressure_force<2>(-2.0, 3.0, Pi, F, rab, true), Vec<2>(6.0, -12.0));
  // ... and in contact only b's pressure pushes: -(0 + 3 + 0.5) (-4) = 14.
  EXPECT_EQ(pair::pressure_force<2>(-2.0, 3.0, Pi, F, rab, false), Vec<2>(14.0, -28.0));
  // Two particles in tension in contact: no force but the viscous one.
  EXPECT_EQ(pair::pressure_force<2>(-2.0, -3.0, 0.0, F, rab, false), Vec<2>(0.0, 0.0));
  // Positive pressures are the same either way.
  EXPECT_EQ(pair::pressure_force<2>(2.0, 3.0, Pi, F, rab, false), g);
}

// Pi_ab = (-alpha c_ab mu + beta mu^2) / rho_ab, beta = 2 alpha,
// mu = h v_ab . r_ab / (r^2 + eps^2 h^2), for approaching pairs only.
TEST(PairTerms, ViscosityByHand) {
  // alpha = 1, c = 2, rho_ab = 2, h = 1, v.r = -1, r^2 = 1, eps = 0: mu = -1,
  // Pi = (-1 * 2 * -1 + 2 * 1) / 2 = 2.
  EXPECT_EQ(viscosity(1.0, 2.0, 2.0, 0.5, 1.0, -1.0, 1.0, 0.0), 2.0);
  // eps = 0.1: mu = -1 / 1.01, Pi = (2 mu + 2 mu^2) / 2 = -mu + mu^2.
  const double mu = -1.0 / 1.01;
  EXPECT_NEAR(viscosity(1.0, 2.0, 2.0, 0.5, 1.0, -1.0, 1.0, 0.1), -mu + mu * mu, 1e-15);
  // alpha = 0.5, c = 3, rho_ab = 4, h = 2, v.r = -0.5, r^2 = 0.75, eps = 0:
  // mu = -1 / 0.75 = -4/3, Pi = (0.5 * 3 * 4/3 + 16/9) / 4 = (2 + 16/9) / 4 = 17/18.
  EXPECT_NEAR(viscosity(0.5, 2.0, 3.0, 0.25, 2.0, -0.5, 0.75, 0.0), 17.0 / 18.0, 1e-15);
  // Receding or sliding pairs: none.
  EXPECT_EQ(viscosity(1.0, 2.0, 2.0, 0.5, 1.0, 1.0, 1.0, 0.1), 0.0);
  EXPECT_EQ(viscosity(1.0, 2.0, 2.0, 0.5, 1.0, 0.0, 1.0, 0.1), 0.0);
  // The viscous force of the first case: -(0 + 2) F r_ab, repulsive for F < 0.
  EXPECT_EQ(pair::pressure_force<1>(0.0, 0.0, 2.0, -0.25, Vec<1>(-2.0), true), Vec<1>(-1.0));
}

// Viscosity acts on approaching pairs only: Pi_ab >= 0, its force decelerates the approach,
// and its work heats both particles.
TEST(PairTerms, ViscosityDampsApproachAndHeats) {
  std::mt19937 rng(5);
  int approaching = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Particle<3> a = random_particle<3>(rng), b = random_particle<3>(rng);
    const PairValues<3> q = pair_values(a, b);
    const double Pi = viscosity(q.alpha_ab, 2.0, q.c_ab, q.inv_rho_ab, q.h_ab, q.vdotr, q.r2, 0.1);
    if (q.vdotr >= 0) {
      EXPECT_EQ(Pi, 0.0);
      continue;
    }
    EXPECT_GT(Pi, 0.0);
    if (!(q.F < 0)) continue;
    ++approaching;
    const Vec<3> g = pair::pressure_force<3>(0.0, 0.0, Pi, q.F, q.rab, true);
    EXPECT_LT(q.vab.dot(g), 0.0);  // d(v_ab)/dt = (m_a + m_b) g_ab opposes v_ab
    EXPECT_GT(pair::work_rate<3>(b.m, q.vab, g), 0.0);
    EXPECT_GT(pair::work_rate<3>(a.m, -q.vab, -g), 0.0);
  }
  EXPECT_GT(approaching, 50);
}

// The expansion term (DissipationParams::expansion): by hand, Pi = -alpha c (v.r / r) / rho;
// on random receding pairs it is negative, symmetric, slows the parting and heats both
// particles, as the approach's viscosity does.
TEST(PairTerms, ExpansionViscosityDampsPartingAndHeats) {
  // alpha = 0.5, c = 3, rho_ab = 4, v.r = 0.5, r = 0.5: Pi = -0.5 * 3 * 1 / 4 = -3/8.
  EXPECT_DOUBLE_EQ(expansion_viscosity(0.5, 3.0, 0.25, 0.5, 2.0), -0.375);
  std::mt19937 rng(17);
  int receding = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Particle<3> a = random_particle<3>(rng), b = random_particle<3>(rng);
    const PairValues<3> ab = pair_values(a, b), ba = pair_values(b, a);
    if (!(ab.vdotr > 0) || !(ab.F < 0)) continue;
    ++receding;
    const double Pi = expansion_viscosity(ab.alpha_ab, ab.c_ab, ab.inv_rho_ab, ab.vdotr, ab.inv_dist);
    EXPECT_LT(Pi, 0.0);
    EXPECT_EQ(Pi, expansion_viscosity(ba.alpha_ab, ba.c_ab, ba.inv_rho_ab, ba.vdotr, ba.inv_dist));
    const Vec<3> g = pair::pressure_force<3>(0.0, 0.0, Pi, ab.F, ab.rab, true);
    EXPECT_LT(ab.vab.dot(g), 0.0);
    EXPECT_GT(pair::work_rate<3>(b.m, ab.vab, g), 0.0);
    EXPECT_GT(pair::work_rate<3>(a.m, -ab.vab, -g), 0.0);
  }
  EXPECT_GT(receding, 50);
}

TEST(PairTerms, ExpansionViscosityWhereItIsAsked) {
  using E = DissipationParams::Expansion;
  const double F[] = {0.0, 0.95, 0.9, 1.0, 0.89};
  EXPECT_FALSE(dissipates_expansion(E::none, 0.9, F, 1, 3));
  EXPECT_TRUE(dissipates_expansion(E::all, 0.9, F, 0, 4));
  EXPECT_TRUE(dissipates_expansion(E::all, 0.9, nullptr, 0, 1));
  EXPECT_TRUE(dissipates_expansion(E::products, 0.9, F, 1, 3));   // both burnt
  EXPECT_TRUE(dissipates_expansion(E::products, 0.9, F, 2, 3));   // at F_min
  EXPECT_FALSE(dissipates_expansion(E::products, 0.9, F, 3, 4));  // one still burning
  EXPECT_FALSE(dissipates_expansion(E::products, 0.9, F, 0, 3));  // one unburnt
  EXPECT_FALSE(dissipates_expansion(E::products, 0.9, nullptr, 0, 1));  // no reaction
}

// F (S_a + S_b) . r_ab: S_a + S_b = [[1, 2], [2, -1]], times (1, 1) = (3, 1), times F = -2.
TEST(PairTerms, StrengthForceByHand) {
  Tensor<2> Sa, Sb;
  Sa << 1, 0, 0, -1;
  Sb << 0, 2, 2, 0;
  EXPECT_EQ(pair::strength_force<2>(Sa, Sb, -2.0, Vec<2>(1.0, 1.0)), Vec<2>(-6.0, -2.0));
}

// s_ab = 1, r_core = 0.5, r = 0.25: depth 1/2, C = 1, m_a + m_b = 2:
// g = 2 * 1 * 1/4 / (1 * 2 * 0.25) r_ab = r_ab, repulsive; zero at and beyond r_core.
TEST(PairTerms, ContactCoreByHand) {
  const Vec<2> rab(0.25, 0.0);
  EXPECT_TRUE(pair::in_contact_core(0.25, 0.5, 0.5, 1.5));
  EXPECT_EQ(pair::contact_core_force<2>(rab, 0.25, 0.5, 0.5, 1.5, 0.5, 1.5, 0.5, 1.5), rab);
  EXPECT_FALSE(pair::in_contact_core(0.5, 0.5, 0.5, 1.5));
  EXPECT_EQ(pair::contact_core_force<2>(Vec<2>(0.5, 0.0), 0.5, 0.5, 0.5, 1.5, 0.5, 1.5, 0.5, 1.5),
            Vec<2>(0.0, 0.0));
}

// The tensile correction's f = W(r) / W(dx) is 1 at the reference spacing dx = h / 1.5 and
// the term is f^n F (R_a + R_b) . r_ab.
TEST(PairTerms, TensileCorrectionAtTheReferenceSpacing) {
  const double h = 0.8, dx = h / 1.5;
  const auto [W, F] = Wendland<2>::value_and_gradient(dx, h);
  Tensor<2> R = Tensor<2>::Zero();
  R(0, 0) = -0.25;
  const Vec<2> t = pair::tensile_force<2>(W, h, pair::tensile_reference<2>(1.5), 4.0, F, R, R,
                                          Vec<2>(dx, 0.0));
  EXPECT_NEAR(t[0], F * -0.5 * dx, 1e-14 * std::abs(F * dx));
  EXPECT_EQ(t[1], 0.0);
}

// de_a = -1/2 m_b v_ab . g_ab and de_b = -1/2 m_a v_ab . g_ab: the pair's heating is split
// per unit of the other's mass, and kinetic plus internal energy is conserved.
template <int D>
void work_is_shared_and_conserves_energy() {
  std::mt19937 rng(23 + D);
  for (int trial = 0; trial < 300; ++trial) {
    Particle<D> a = random_particle<D>(rng), b = random_particle<D>(rng);
    if (trial % 3 == 0) b.m = a.m;
    const Forces<D> fab = forces(a, b, true, 0.1), fba = forces(b, a, true, 0.1);
    const Vec<D> g_ab = fab.viscous + fab.strength + fab.core + fab.tensile;
    const Vec<D> g_ba = fba.viscous + fba.strength + fba.core + fba.tensile;
    const double de_a = pair::work_rate<D>(b.m, a.v - b.v, g_ab);
    const double de_b = pair::work_rate<D>(a.m, b.v - a.v, g_ba);
    // Per unit of the other's mass, the same heating (exactly for equal masses).
    EXPECT_NEAR(de_a / b.m, de_b / a.m, 1e-15 * std::abs(de_a / b.m)) << "D = " << D;
    if (a.m == b.m) { EXPECT_EQ(de_a, de_b) << "D = " << D << ", trial " << trial; }
    const double kinetic = a.m * a.v.dot(b.m * g_ab) + b.m * b.v.dot(a.m * g_ba);
    const double scale = a.m * b.m * g_ab.norm() * (a.v.norm() + b.v.norm());
    EXPECT_NEAR(kinetic + a.m * de_a + b.m * de_b, 0.0, 1e-14 * scale) << "D = " << D;
  }
}

TEST(PairTerms, WorkIsSharedAndConservesEnergy) {
  work_is_shared_and_conserves_energy<1>();
  work_is_shared_and_conserves_energy<2>();
  work_is_shared_and_conserves_energy<3>();
  // Work by hand: -1/2 * 2 * (1, 2) . (3, -1) = -1.
  EXPECT_EQ(pair::work_rate<2>(2.0, Vec<2>(1.0, 2.0), Vec<2>(3.0, -1.0)), -1.0);
}

// The own split (SphParams::own_work): with g_ab + shift_ab in place of g_ab, each particle
// gets its own pressure and stress work, -m_b (P_a / rho_a^2 F r_ab - S_a / rho_a^2 . r_ab F)
// . v_ab for a, plus half of the viscous, core and tensile work; the two shares still sum to
// the pair's work (the kinetic energy the force takes), for coupled and uncoupled pairs.
template <int D>
void own_work_is_each_ones_and_conserves_energy() {
  std::mt19937 rng(41 + D);
  for (int trial = 0; trial < 300; ++trial) {
    const Particle<D> a = random_particle<D>(rng), b = random_particle<D>(rng);
    for (bool coupled : {true, false}) {
      const PairValues<D> ab = pair_values(a, b), ba = pair_values(b, a);
      const Forces<D> fab = forces(a, b, coupled, 0.1), fba = forces(b, a, coupled, 0.1);
      const Vec<D> g_ab = fab.viscous + fab.strength + fab.core + fab.tensile;
      const Vec<D> g_ba = fba.viscous + fba.strength + fba.core + fba.tensile;
      const Vec<D> shift_ab =
          pair::own_pressure_shift<D>(a.P_over_rho2(), b.P_over_rho2(), ab.F, ab.rab, coupled) +
          pair::own_strength_shift<D>(a.S_over_rho2, b.S_over_rho2, ab.F, ab.rab);
      const Vec<D> shift_ba =
          pair::own_pressure_shift<D>(b.P_over_rho2(), a.P_over_rho2(), ba.F, ba.rab, coupled) +
          pair::own_strength_shift<D>(b.S_over_rho2, a.S_over_rho2, ba.F, ba.rab);
      const double de_a = pair::work_rate<D>(b.m, ab.vab, Vec<D>(g_ab + shift_ab));
      const double de_b = pair::work_rate<D>(a.m, ba.vab, Vec<D>(g_ba + shift_ba));
      // a's own part of the force, by hand: its pressure (contact: only a push) and stress,
      // and half of the rest.
      const double P_a = coupled ? a.P_over_rho2() : std::max(a.P_over_rho2(), 0.0);
      const Vec<D> own_a = -P_a * ab.F * ab.rab + ab.F * (a.S_over_rho2 * ab.rab);
      const Vec<D> shared = g_ab - fab.pressure - fab.strength;  // viscous, core, tensile
      const double expected_a = -b.m * ab.vab.dot(own_a + 0.5 * shared);
      const double scale = b.m * ab.vab.norm() * (g_ab.norm() + own_a.norm());
      EXPECT_NEAR(de_a, expected_a, 1e-14 * scale) << "D = " << D << ", trial " << trial;
      const double kinetic = a.m * a.v.dot(b.m * g_ab) + b.m * b.v.dot(a.m * g_ba);
      const double total = a.m * b.m * (g_ab.norm() * (a.v.norm() + b.v.norm()) +
                                        shift_ab.norm() * ab.vab.norm());
      EXPECT_NEAR(kinetic + a.m * de_a + b.m * de_b, 0.0, 1e-14 * total) << "D = " << D;
    }
  }
  // A particle at P = 0 beside a compressed one, parting (a free face released): the equal
  // split cools it by half its neighbour's expansion work, the own split leaves it alone.
  const Vec<1> rab(-0.5), vab(-1.0);  // a left of b, moving apart
  const double F = Wendland<1>::value_and_gradient(0.5, 1.0).F;
  const Vec<1> g = pair::pressure_force<1>(0.0, 2.0, 0.0, F, rab, true);
  const Vec<1> shift = pair::own_pressure_shift<1>(0.0, 2.0, F, rab, true);
  EXPECT_LT(pair::work_rate<1>(1.0, vab, g), 0.0);
  EXPECT_EQ(pair::work_rate<1>(1.0, vab, Vec<1>(g + shift)), 0.0);
  // ... and the compressed one expands by the whole of the pair's work, twice its equal share.
  EXPECT_DOUBLE_EQ(pair::work_rate<1>(1.0, Vec<1>(-vab), Vec<1>(-g + shift)),
                   2.0 * pair::work_rate<1>(1.0, Vec<1>(-vab), Vec<1>(-g)));
}

TEST(PairTerms, OwnWorkIsEachOnesAndConservesEnergy) {
  own_work_is_each_ones_and_conserves_energy<1>();
  own_work_is_each_ones_and_conserves_energy<2>();
  own_work_is_each_ones_and_conserves_energy<3>();
}

// d(ln rho_a)/dt = V_b v_ab . r_ab F: the same v.r F for both, compression (v.r < 0,
// F < 0) raises both densities; the signal speed is the pair's.
template <int D>
void density_and_signal_are_symmetric() {
  std::mt19937 rng(31 + D);
  for (int trial = 0; trial < 300; ++trial) {
    const Particle<D> a = random_particle<D>(rng), b = random_particle<D>(rng);
    const PairValues<D> ab = pair_values(a, b), ba = pair_values(b, a);
    const double da = pair::density_rate(b.volume(), ab.vdotr, ab.F);
    const double db = pair::density_rate(a.volume(), ba.vdotr, ba.F);
    EXPECT_EQ(pair::density_rate(1.0, ab.vdotr, ab.F), pair::density_rate(1.0, ba.vdotr, ba.F));
    if (ab.F < 0 && ab.vdotr < 0) {
      EXPECT_GT(da, 0.0);
      EXPECT_GT(db, 0.0);
    }
    EXPECT_EQ(pair::signal_speed(ab.c_ab, ab.vdotr, ab.inv_dist),
              pair::signal_speed(ba.c_ab, ba.vdotr, ba.inv_dist));
    if (ab.vdotr < 0) { EXPECT_GT(pair::signal_speed(ab.c_ab, ab.vdotr, ab.inv_dist), ab.c_ab); }
  }
  EXPECT_EQ(pair::density_rate(2.0, -3.0, -0.5), 3.0);
  EXPECT_EQ(pair::signal_speed(1.0, -3.0, 0.5), 4.0);
  // beta 4, alpha 1.5: 1.5 c + 4 |v.r| / r = 1.5 + 6; an alpha below 1 leaves c as it is.
  EXPECT_EQ(pair::signal_speed(1.0, -3.0, 0.5, 4.0, 1.5), 7.5);
  EXPECT_EQ(pair::signal_speed(1.0, -3.0, 0.5, 4.0, 0.5), 7.0);
}

TEST(PairTerms, DensityAndSignalSpeedAreSymmetric) {
  density_and_signal_are_symmetric<1>();
  density_and_signal_are_symmetric<2>();
  density_and_signal_are_symmetric<3>();
}

// Conduction moves energy from hot to cold: m_a de_a + m_b de_b = 0 for the pair (exactly
// for equal masses) and de_a < 0 when e_a > e_b. So does the Laplacian of e.
template <int D>
void conduction_moves_heat_from_hot_to_cold() {
  std::mt19937 rng(41 + D);
  int live = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Particle<D> a = random_particle<D>(rng), b = random_particle<D>(rng);
    if (trial % 3 == 0) b.m = a.m;
    const PairValues<D> ab = pair_values(a, b), ba = pair_values(b, a);
    const double de_a = pair::conduction_rate(b.m, ab.lambda_ab, a.P, b.P, ab.inv_rho_ab,
                                              ab.de_ab, ab.dist, ab.F);
    const double de_b = pair::conduction_rate(a.m, ba.lambda_ab, b.P, a.P, ba.inv_rho_ab,
                                              ba.de_ab, ba.dist, ba.F);
    if (a.m == b.m) { EXPECT_EQ(de_a, -de_b) << "D = " << D << ", trial " << trial; }
    EXPECT_NEAR(a.m * de_a + b.m * de_b, 0.0, 4e-15 * std::abs(a.m * de_a));
    if (ab.F < 0 && a.P != b.P) {
      ++live;
      if (a.e > b.e) {
        EXPECT_LT(de_a, 0.0);
        EXPECT_GT(de_b, 0.0);
      } else if (a.e < b.e) {
        EXPECT_GT(de_a, 0.0);
        EXPECT_LT(de_b, 0.0);
      }
    }
    // The Laplacian of e: negative at the hot particle, the same flux either way.
    const double lap_a = pair::energy_laplacian(b.volume(), ab.de_ab, ab.F);
    const double lap_b = pair::energy_laplacian(a.volume(), ba.de_ab, ba.F);
    EXPECT_EQ(pair::energy_laplacian(1.0, ab.de_ab, ab.F),
              -pair::energy_laplacian(1.0, ba.de_ab, ba.F));
    if (ab.F < 0 && a.e > b.e) {
      EXPECT_LT(lap_a, 0.0);
      EXPECT_GT(lap_b, 0.0);
    }
  }
  EXPECT_GT(live, 100);
  // By hand: m_b = 2, lambda = 0.5, u_sig = sqrt(|3 - 1| * 2) = 2, de = 1, r = 0.5,
  // F = -2, 1 / rho_ab = 2: 2 * 0.5 * 2 * 1 * 0.5 * -2 * 2 = -4.
  EXPECT_EQ(pair::conduction_rate(2.0, 0.5, 3.0, 1.0, 2.0, 1.0, 0.5, -2.0), -4.0);
}

TEST(PairTerms, ConductionMovesHeatFromHotToCold) {
  conduction_moves_heat_from_hot_to_cold<1>();
  conduction_moves_heat_from_hot_to_cold<2>();
  conduction_moves_heat_from_hot_to_cold<3>();
}

// XSPH: -chi m_b W / rho_ab v_ab draws a's velocity toward b's; the two corrections carry
// opposite momenta (exactly opposite velocities for equal masses).
template <int D>
void xsph_is_antisymmetric() {
  std::mt19937 rng(53 + D);
  for (int trial = 0; trial < 300; ++trial) {
    Particle<D> a = random_particle<D>(rng), b = random_particle<D>(rng);
    if (trial % 3 == 0) b.m = a.m;
    const PairValues<D> ab = pair_values(a, b), ba = pair_values(b, a);
    const Vec<D> xa = pair::xsph_velocity<D>(b.m, 0.5, ab.W, ab.inv_rho_ab, ab.vab);
    const Vec<D> xb = pair::xsph_velocity<D>(a.m, 0.5, ba.W, ba.inv_rho_ab, ba.vab);
    if (a.m == b.m) expect_negated<D>(xa, xb, "XSPH", trial);
    EXPECT_LE((a.m * xa + b.m * xb).norm(), 4e-15 * a.m * xa.norm());
    if (ab.W > 0) { EXPECT_LT(xa.dot(ab.vab), 0.0); }
  }
  // By hand: -(2 * 0.5 * 3 * 0.25) (1, -2) = (-0.75, 1.5).
  EXPECT_EQ(pair::xsph_velocity<2>(2.0, 0.5, 3.0, 0.25, Vec<2>(1.0, -2.0)), Vec<2>(-0.75, 1.5));
}

TEST(PairTerms, XsphIsAntisymmetric) {
  xsph_is_antisymmetric<1>();
  xsph_is_antisymmetric<2>();
  xsph_is_antisymmetric<3>();
}

// L_a = -V_b F v_ab r_ab^T: both particles of the pair see the same gradient (per unit of the
// other's volume); with F < 0 a pair drawing apart along r_ab stretches: L : r r^T > 0.
template <int D>
void velocity_gradient_is_symmetric() {
  std::mt19937 rng(67 + D);
  for (int trial = 0; trial < 300; ++trial) {
    const Particle<D> a = random_particle<D>(rng), b = random_particle<D>(rng);
    const PairValues<D> ab = pair_values(a, b), ba = pair_values(b, a);
    const Tensor<D> La = pair::velocity_gradient<D>(1.0, ab.F, ab.vab, ab.rab);
    const Tensor<D> Lb = pair::velocity_gradient<D>(1.0, ba.F, ba.vab, ba.rab);
    EXPECT_EQ(La, Lb) << "D = " << D << ", trial " << trial;
    const double stretch = ab.rab.dot(La * ab.rab);
    if (ab.F < 0 && ab.vdotr > 0) { EXPECT_GT(stretch, 0.0); }
    if (ab.F < 0 && ab.vdotr < 0) { EXPECT_LT(stretch, 0.0); }
  }
}

TEST(PairTerms, VelocityGradientIsSymmetric) {
  velocity_gradient_is_symmetric<1>();
  velocity_gradient_is_symmetric<2>();
  velocity_gradient_is_symmetric<3>();
  // By hand: V = 2, F = -0.5, v_ab = (1, 0), r_ab = (0, 3): -(2 * -0.5) v r^T = [[0, 3], [0, 0]].
  Tensor<2> L;
  L << 0, 3, 0, 0;
  EXPECT_EQ(pair::velocity_gradient<2>(2.0, -0.5, Vec<2>(1.0, 0.0), Vec<2>(0.0, 3.0)), L);
}

// compute_rates runs the loop compiled for exactly the optional terms asked for.
TEST(PairTerms, LoopIsChosenForEachSetOfTerms) {
  for (int mask = 0; mask < 32; ++mask) {
    const PairTerms want{(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0, (mask & 8) != 0,
                         (mask & 16) != 0};
    PairTerms got{!want.strength, !want.core, !want.tensile, !want.conduction, !want.xsph};
    int calls = 0;
    with_pair_terms(want, [&]<PairTerms T>() {
      got = T;
      ++calls;
    });
    EXPECT_EQ(calls, 1);
    EXPECT_EQ(got.strength, want.strength) << mask;
    EXPECT_EQ(got.core, want.core) << mask;
    EXPECT_EQ(got.tensile, want.tensile) << mask;
    EXPECT_EQ(got.conduction, want.conduction) << mask;
    EXPECT_EQ(got.xsph, want.xsph) << mask;
  }
}

// The flags of a scene: conduction only where some lambda is positive, XSPH where chi > 0.
TEST(PairTerms, TermsOfAScene) {
  ParticleSet<1> p;
  p.resize(3);
  SphParams prm;
  prm.core.enabled = false;
  prm.xsph_chi = 0;
  PairTerms t = pair_terms_of(p, prm);
  EXPECT_FALSE(t.strength || t.core || t.tensile || t.conduction || t.xsph);
  p.lambda[2] = 0.1;
  prm.xsph_chi = 0.5;
  prm.core.enabled = prm.tensile.enabled = true;
  t = pair_terms_of(p, prm);
  EXPECT_TRUE(t.core && t.tensile && t.conduction && t.xsph);
  EXPECT_FALSE(t.strength);
}

}  // namespace

// beta = beta_ratio alpha (issue 10's default 4): alpha = 1, c = 2, rho_ab = 2, h = 1,
// v.r = -1, r^2 = 1, eps = 0: mu = -1, Pi = (-1 * 2 * -1 + 4 * 1) / 2 = 3.
TEST(PairTerms, ViscosityWithItsOwnBeta) {
  EXPECT_EQ(viscosity(1.0, 4.0, 2.0, 0.5, 1.0, -1.0, 1.0, 0.0), 3.0);
  EXPECT_EQ(viscosity(1.0, 0.0, 2.0, 0.5, 1.0, -1.0, 1.0, 0.0), 1.0);  // the linear term alone
}

// The reconstructed approach (Rosswog 2020): zero in a linear flow, the whole jump where the
// two gradients disagree in sign, and the same value for a-b as for b-a, bit for bit.
TEST(PairTerms, ReconstructionCancelsALinearFlowAndKeepsAJump) {
  const Tensor<2> G = (Tensor<2>() << -0.3, 0.1, 0.2, -0.5).finished();  // dv_k/dx_l
  const Vec<2> xa(0.2, -0.1), xb(0.9, 0.4);
  const Vec<2> va = G * xa, vb = G * xb;  // v = G x: linear, the same gradient everywhere
  const Vec<2> rab = xa - xb, vab = va - vb;
  EXPECT_NEAR(pair::reconstructed_approach<2>(vab, rab, G, G, 1.0), 0.0, 1e-15);
  EXPECT_NE(vab.dot(rab), 0.0);
  // Opposite projected gradients (an extremum of the flow, as inside a shock's ringing):
  // the limiter gives 0, the jump is the particles' own.
  const Tensor<2> Gb = -G;
  EXPECT_EQ(pair::reconstructed_approach<2>(vab, rab, G, Gb, 1.0), vab.dot(rab));
  // A close approach (r < 1/2 spacing) gets the jump back smoothly: at 0.2 spacing,
  // exp(-(0.3 / 0.2)^2) = 0.105 of the reconstruction is left.
  const double full = vab.dot(rab), at_02 = pair::reconstructed_approach<2>(vab, rab, G, G, 0.2);
  EXPECT_NEAR(at_02, full * (1 - std::exp(-2.25)), 1e-14);
  // Swapping a and b.
  const Tensor<2> G2 = (Tensor<2>() << -0.7, 0.05, 0.0, -0.2).finished();
  EXPECT_EQ(pair::reconstructed_approach<2>(vab, rab, G, G2, 0.8),
            pair::reconstructed_approach<2>(-vab, -rab, G2, G, 0.8));
}

// Cullen & Dehnen's alpha: at once to the target where compression sets in, else a decay
// to it over tau = h / (decay_C c); no rise where the flow expands.
TEST(Dissipation, CullenDehnenRisesAtOnceAndDecaysOverTau) {
  const double h = 0.01, c = 2.0, dt = 1e-4, alpha_max = 1.0, C = 0.1;
  // div v from -10 to -110 over dt: A = 1e6, (2h)^2 A = 400 = 100 c^2 -> 100/101 alpha_max.
  EXPECT_NEAR(cullen_dehnen_alpha(0.0, -110.0, -10.0, dt, h, c, alpha_max, C), 100.0 / 101.0, 1e-12);
  // Steady flow: the target is 0, alpha decays by exp(-dt C c / h).
  EXPECT_NEAR(cullen_dehnen_alpha(0.5, -50.0, -50.0, dt, h, c, alpha_max, C),
              0.5 * std::exp(-dt * C * c / h), 1e-15);
  // Expanding (div v > 0), however fast div v changes: no source.
  EXPECT_NEAR(cullen_dehnen_alpha(0.5, 10.0, 200.0, dt, h, c, alpha_max, C),
              0.5 * std::exp(-dt * C * c / h), 1e-15);
}
