// Elastic-plastic SPH: the objective rotation of the deviator, the von Mises return, and the
// elastic precursor in uniaxial strain against sqrt((K + 4G/3) / rho).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "particles/time_step.hpp"
#include "src/materials/strength.hpp"
#include "src/scene/flyer_scene.hpp"
#include "src/deck/config.hpp"
#include "src/driver/simulation.hpp"

namespace {

using namespace ignis;
using sph::Tensor;

// A stress carried by a rigid rotation at angular velocity w turns with the body:
// S(t) = R(wt) S0 R(wt)^T. RK4 on dS/dt of Eq. 2.13 over a quarter turn, 2000 steps: the
// integration error (dt w)^4 is far below the 1e-9 asserted.
TEST(Deviator, RigidRotationTurnsTheStressWithTheBody) {
  const double w = 2.0, G = 1.0;
  Tensor<2> L;
  L << 0, -w, w, 0;  // v = w (-y, x): L_kl = dv_k/dx_l
  Tensor<2> S;
  S << 0.3, 0.1, 0.1, -0.2;
  const Tensor<2> S0 = S;
  const double t_end = 0.25 * std::numbers::pi / w;
  const int steps = 2000;
  const double dt = t_end / steps;
  auto f = [&](const Tensor<2>& s) { return sph::deviatoric_rate<2>(L, s, G); };
  for (int k = 0; k < steps; ++k) {
    const Tensor<2> k1 = f(S), k2 = f(S + 0.5 * dt * k1), k3 = f(S + 0.5 * dt * k2),
                    k4 = f(S + dt * k3);
    S += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const double c = std::cos(w * t_end), s = std::sin(w * t_end);
  Tensor<2> R;
  R << c, -s, s, c;
  EXPECT_LT((S - R * S0 * R.transpose()).norm(), 1e-9);
}

// Pure shear strain rate: dS_xy/dt = 2 G eps_xy, the trace stays zero (out-of-plane too).
TEST(Deviator, ShearAndVolumetricRates) {
  Tensor<3> L = Tensor<3>::Zero();
  L(0, 1) = 0.4;  // simple shear: eps_xy = 0.2, spin 0.2
  const Tensor<3> dS = sph::deviatoric_rate<3>(L, Tensor<3>::Zero(), 1.5);
  EXPECT_DOUBLE_EQ(dS(0, 1), 2 * 1.5 * 0.2);
  Tensor<1> compress;
  compress << -1.0;  // uniaxial strain: dS_xx/dt = 2G (eps - eps/3) = 4/3 G eps
  EXPECT_DOUBLE_EQ(sph::deviatoric_rate<1>(compress, Tensor<1>::Zero(), 1.5)(0, 0), -2.0);
}

// J2 of the stored in-plane deviators against the full 3 x 3 deviator they stand for.
TEST(Deviator, SecondInvariantIncludesTheOutOfPlaneDiagonal) {
  Tensor<2> S2;
  S2 << 0.3, 0.1, 0.1, -0.1;
  Tensor<3> full = Tensor<3>::Zero();
  full.topLeftCorner<2, 2>() = S2;
  full(2, 2) = -S2.trace();
  EXPECT_DOUBLE_EQ(sph::second_invariant<2>(S2), 0.5 * full.squaredNorm());
  Tensor<1> S1;
  S1 << 0.4;
  EXPECT_DOUBLE_EQ(sph::second_invariant<1>(S1), 0.5 * (0.16 + 2 * 0.04));
}

TEST(Deviator, RadialReturnLandsOnTheYieldSurface) {
  Tensor<2> S;
  S << 1.0, 0.5, 0.5, -0.4;
  const double G = 2.0, Y = 0.7;
  const double s_eq = std::sqrt(3 * sph::second_invariant<2>(S));
  const double d_eps = sph::radial_return<2>(S, Y, G);
  EXPECT_NEAR(std::sqrt(3 * sph::second_invariant<2>(S)), Y, 1e-14);
  EXPECT_NEAR(d_eps, (s_eq - Y) / (3 * G), 1e-15);
  EXPECT_EQ(sph::radial_return<2>(S, 1.0, G), 0.0);  // inside: untouched
}

// A Kapton bar [0, 2 mm) hit by a Kapton flyer [-0.4, 0) at 50 m/s (particle velocity
// u = 25 m/s, S_xx = 11 MPa, below 2/3 Y0 = 32 MPa: elastic). The velocity front moves at the
// speed U of the elastic Hugoniot from rest: rho0 U u = P(rho, e) + 4/3 G ln(rho / rho0) with
// rho = rho0 / (1 - u / U) and e = u^2 / 2 (the jump conditions, Mie-Grueneisen's P, the
// deviator that uniaxial strain builds), 2.926 km/s: 1.1 % above the small-amplitude
// longitudinal speed c_L = sqrt(C0^2 + 4G/(3 rho0)) = 2.893 km/s (the Hugoniot's slope), 6.9 %
// above the bulk sound speed C0 = 2.737 km/s; the stress behind it is -rho0 U u.

// Where v falls through `level` for the last time along x (particles sorted along x),
// linear between the two particles that straddle it: a position finer than the spacing.
double front_position(const sph::ParticleSet<1>& p, double level) {
  double x = -1;
  for (std::size_t a = 0; a + 1 < p.n_real; ++a) {
    const double v0 = p.v[a][0], v1 = p.v[a + 1][0];
    if (p.x[a][0] > 0 && v0 >= level && v1 < level)
      x = p.x[a][0] + (v0 - level) / (v0 - v1) * (p.x[a + 1][0] - p.x[a][0]);
  }
  return x;
}

// U of the elastic Hugoniot above: U = sqrt(U f(U)) with f(U) = sigma(U) / (rho0 u) (the
// plain iteration U = f(U) alternates, f being about c^2 / U).
double elastic_hugoniot_speed(const Material& m, double G, double u) {
  const double rho0 = m.rho0();
  double U = 3.0;
  for (int it = 0; it < 200; ++it) {
    const double rho = rho0 / (1.0 - u / U);
    const double sigma = material_state(m, rho, 0.5 * u * u, 0.0, nullptr).P +
                         4.0 / 3.0 * G * std::log(rho / rho0);
    U = std::sqrt(U * sigma / (rho0 * u));
  }
  return U;
}

TEST(ElasticPrecursor, TravelsAtTheLongitudinalSoundSpeed) {
  const double dx = 0.002, v = 0.05;
  MaterialsConfig mc;
  Scene<1> bar;
  bar.materials.add(kapton_material(mc, true, 0.0));
  const Material& kapton = bar.materials[0];
  const double G = kapton.strength.G, C0 = std::get<materials::MieGruneisen>(kapton.eos).C0;
  auto& p = bar.particles;
  const double rho0 = kapton.rho0();
  for (double x = -0.4 + 0.5 * dx; x < 2.0; x += dx) {
    const std::size_t a = p.size();
    p.resize(a + 1);
    p.x[a][0] = x;
    p.v[a][0] = x < 0 ? v : 0.0;
    p.rho[a] = rho0;
    p.m[a] = rho0 * dx;
    p.h[a] = 1.5 * dx;
    p.material[a] = 0;
  }
  p.n_real = p.size();
  p.enable_strength();
  sph::SphParams prm;
  prm.core.enabled = false;  // 1D, as the decks have it
  Simulation<1> sim(std::move(bar), prm, StepSettings{});
  std::vector<std::pair<double, double>> fronts;
  for (double t_probe : {0.2, 0.5}) {
    sim.run_until(t_probe);
    fronts.emplace_back(sim.time(), front_position(sim.particles(), 0.25 * v));
  }
  const double c_L = std::sqrt(C0 * C0 + 4.0 * G / (3.0 * rho0));
  const double U = elastic_hugoniot_speed(kapton, G, 0.5 * v);
  EXPECT_NEAR(U, 2.926, 1e-3);  // the Hugoniot by hand, as above
  const double speed = (fronts[1].second - fronts[0].second) / (fronts[1].first - fronts[0].first);
  // The front's shape settles within a few h; over 0.3 us the half-amplitude point's speed
  // is the wave speed. Measured: 2.9228 (-0.11 %); 0.5 % keeps c_L (-1.1 %) out. Without the
  // lattice moment correction (sph.moment_correction) it is 2.8868, 1.3 % slow: the
  // gradient's moment 80/81 at h = 1.5 dx, which the test's first form (against c_L, at the
  // particles' positions) had cancelled against the Hugoniot's 1.1 %.
  std::printf("elastic front %.4f km/s, the Hugoniot's %.4f\n", speed, U);
  EXPECT_NEAR(speed, U, 0.005 * U) << "c_L " << c_L << ", bulk speed " << C0;
  // Behind the front and ahead of the release from the flyer's rear (it enters the bar at
  // 2 x 0.4 / c_L = 0.28 us and is at 0.64 mm by 0.5 us; the front is at 1.45 mm), averaged
  // over [0.75, 1.35] mm where the undamped elastic ringing (about 8 %) averages out: the
  // stress and particle velocity obey the jump condition sigma_xx = -rho0 U u, and u is half
  // the impact velocity.
  double sigma = 0, u = 0;
  int n = 0;
  const auto& q = sim.particles();
  for (std::size_t a = 0; a < q.n_real; ++a)
    if (q.x[a][0] > 0.75 && q.x[a][0] < 1.35) {
      sigma += q.S[a](0, 0) - q.P[a];
      u += q.v[a][0];
      ++n;
    }
  sigma /= n;
  u /= n;
  EXPECT_NEAR(u, 0.5 * v, 0.03 * 0.5 * v);
  EXPECT_NEAR(sigma, -rho0 * U * u, 0.02 * rho0 * U * u);
}

}  // namespace
