// The exact solutions of src/verification against published values and against the
// conservation laws they must satisfy.
//
// Published values: Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics",
// Table 4.2 (star states of tests 1-3, 5 or 6 significant digits) and the Sod shock speed
// 1.75216 quoted with it; Kamm & Timmes, LA-UR-07-2849, the energy constant alpha (4 digits).
// A tabulated value rounded to n digits is within half a unit of its last digit of the
// exact value, so that half unit is the tolerance wherever a table is the reference.
#include "src/verification/riemann.hpp"
#include "src/verification/sedov.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <numbers>
#include <stdexcept>

namespace {

using namespace ignis::verification;

constexpr double kGamma = 1.4;
const RiemannProblem kSod{{1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, kGamma};      // Toro test 1
const RiemannProblem kToro2{{1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, kGamma};     // "123" problem
const RiemannProblem kToro3{{1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, kGamma};  // strong shock

double sound_speed(const GasState& s, double g) { return std::sqrt(g * s.P / s.rho); }

// ---------------------------------------------------------------- Riemann problem

TEST(Riemann, SodStarState) {
  const StarState s = star_state(kSod);
  // Toro Table 4.2, test 1: p* = 0.30313, u* = 0.92745 (5 digits).
  EXPECT_NEAR(s.P, 0.30313, 0.5e-5);
  EXPECT_NEAR(s.u, 0.92745, 0.5e-5);
}

TEST(Riemann, SodProfile) {
  const StarState s = star_state(kSod);
  // Left state ahead of the fan head at -aL = -1.18322.
  EXPECT_EQ(sample(kSod, -2.0).rho, 1.0);
  EXPECT_EQ(sample(kSod, -1.2).P, 1.0);
  // Inside the fan, xi = -0.5: c = (2/(g+1)) (aL + (g-1)/2 (uL - xi)) and the isentrope
  // rho = rhoL (c/aL)^(2/(g-1)), evaluated by hand (python3, double precision).
  const GasState fan = sample(kSod, -0.5);
  EXPECT_NEAR(fan.rho, 0.6029376964981807, 1e-13);
  EXPECT_NEAR(fan.u, 0.5693466305166026, 1e-13);
  EXPECT_NEAR(fan.P, 0.4924718515532225, 1e-13);
  // Star densities, Toro Table 4.2: rho*L = 0.42632 (fan tail -0.070 < xi < u*),
  // rho*R = 0.26557 (u* < xi < shock), 5 digits.
  EXPECT_NEAR(sample(kSod, 0.5).rho, 0.42632, 0.5e-5);
  EXPECT_NEAR(sample(kSod, 1.5).rho, 0.26557, 0.5e-5);
  EXPECT_DOUBLE_EQ(sample(kSod, 0.5).P, s.P);
  EXPECT_DOUBLE_EQ(sample(kSod, 1.5).u, s.u);
  // The shock at 1.75216 (6 digits, so within 5e-6): samples 1e-5 either side straddle it.
  EXPECT_NEAR(sample(kSod, 1.75216 - 1e-5).rho, 0.26557, 0.5e-5);
  EXPECT_EQ(sample(kSod, 1.75216 + 1e-5).rho, 0.125);
  EXPECT_EQ(sample(kSod, 3.0).P, 0.1);
}

TEST(Riemann, SodShockSatisfiesRankineHugoniot) {
  // The shock speed from mass conservation must also conserve momentum and energy:
  // an exact check of the star state, independent of tabulated digits.
  const GasState R = kSod.right;
  const GasState S = sample(kSod, 1.5);
  const double g = kGamma;
  const double speed = (S.rho * S.u - R.rho * R.u) / (S.rho - R.rho);
  EXPECT_NEAR(speed, 1.75216, 0.5e-5);
  const auto momentum_flux = [&](const GasState& w) { return w.rho * w.u * (w.u - speed) + w.P; };
  const auto energy_flux = [&](const GasState& w) {
    const double E = w.P / (g - 1.0) + 0.5 * w.rho * w.u * w.u;
    return E * (w.u - speed) + w.P * w.u;
  };
  // Round-off in the fluxes (terms of order 1) is ~1e-15; 1e-12 leaves room for p* at 1e-12.
  EXPECT_NEAR(momentum_flux(S), momentum_flux(R), 1e-12);
  EXPECT_NEAR(energy_flux(S), energy_flux(R), 1e-12);
}

TEST(Riemann, FanInteriorIsASimpleWave) {
  // Inside the left fan: u - c = xi (the characteristic through the origin), the
  // Riemann invariant u + 2c/(g-1) and the entropy P/rho^g as in the left state.
  // The head and tail of Sod's fan are -1.18322 and -0.07027; these lie between.
  const GasState L = kSod.left;
  const double g = kGamma;
  const double aL = sound_speed(L, g);
  for (double xi : {-1.1, -0.8, -0.5, -0.2, -0.1}) {
    const GasState w = sample(kSod, xi);
    const double c = sound_speed(w, g);
    EXPECT_NEAR(w.u - c, xi, 1e-13) << xi;
    EXPECT_NEAR(w.u + 2.0 * c / (g - 1.0), L.u + 2.0 * aL / (g - 1.0), 1e-13) << xi;
    EXPECT_NEAR(w.P / std::pow(w.rho, g), L.P / std::pow(L.rho, g), 1e-13) << xi;
  }
}

TEST(Riemann, Toro2TwoRarefactions) {
  const StarState s = star_state(kToro2);
  // Toro Table 4.2, test 2: p* = 0.00189 (3 significant digits, 5 decimals), u* = 0
  // (exact by symmetry: the two pressure branches are evaluated identically).
  EXPECT_NEAR(s.P, 0.00189, 0.5e-5);
  EXPECT_EQ(s.u, 0.0);
  // rho*L = rho*R = 0.02185; the fan tails are at -/+0.348.
  EXPECT_NEAR(sample(kToro2, -0.1).rho, 0.02185, 0.5e-5);
  EXPECT_NEAR(sample(kToro2, 0.1).rho, 0.02185, 0.5e-5);
}

TEST(Riemann, Toro3StrongShock) {
  const StarState s = star_state(kToro3);
  // Toro Table 4.2, test 3: p* = 460.894, u* = 19.5975 (6 digits), rho*L = 0.57506,
  // rho*R = 5.99924 (6 digits).
  EXPECT_NEAR(s.P, 460.894, 0.5e-3);
  EXPECT_NEAR(s.u, 19.5975, 0.5e-4);
  EXPECT_NEAR(sample(kToro3, s.u - 1e-6).rho, 0.57506, 0.5e-5);
  EXPECT_NEAR(sample(kToro3, s.u + 1e-6).rho, 5.99924, 0.5e-5);
}

TEST(Riemann, StarRegionCarriesTheStarState) {
  // A different route to u*: the left and right waves must both end at (p*, u*), so the
  // state just either side of the contact carries the same p* and u*; the Rankine-Hugoniot
  // shock and the isentropic fan branches agree with star_state to round-off.
  for (const RiemannProblem& rp : {kSod, kToro2, kToro3}) {
    const StarState s = star_state(rp);
    const GasState l = sample(rp, s.u - 1e-9), r = sample(rp, s.u + 1e-9);
    EXPECT_EQ(l.P, s.P);
    EXPECT_EQ(r.P, s.P);
    EXPECT_EQ(l.u, s.u);
    EXPECT_EQ(r.u, s.u);
  }
}

TEST(Riemann, MirrorSymmetry) {
  // Swapping the sides and negating the velocities is the reflection x -> -x: p* is the
  // same, u* and every sampled u change sign, rho and P are mirrored. The asymmetric
  // fourth problem has a shock on the left and a fan on the right.
  const RiemannProblem mixed{{3.0, 0.5, 5.0}, {0.8, -0.3, 0.2}, 5.0 / 3.0};
  for (const RiemannProblem& rp : {kSod, kToro2, kToro3, mixed}) {
    const RiemannProblem m{
        {rp.right.rho, -rp.right.u, rp.right.P}, {rp.left.rho, -rp.left.u, rp.left.P}, rp.gamma};
    const StarState s = star_state(rp), sm = star_state(m);
    // Relative 1e-13: the two solves run the same operations in another order at most.
    EXPECT_NEAR(sm.P, s.P, 1e-13 * s.P);
    EXPECT_NEAR(sm.u, -s.u, 1e-13 * (1.0 + std::abs(s.u)));
    // A grid that misses the wave edges (where the side chosen is a convention).
    for (int i = 0; i < 200; ++i) {
      const double xi = -50.0 + 0.5003 * i;
      const GasState w = sample(rp, xi), wm = sample(m, -xi);
      EXPECT_NEAR(wm.rho, w.rho, 1e-12 * w.rho) << xi;
      EXPECT_NEAR(wm.u, -w.u, 1e-12 * (1.0 + std::abs(w.u))) << xi;
      EXPECT_NEAR(wm.P, w.P, 1e-12 * w.P) << xi;
    }
  }
}

TEST(Riemann, RejectsVacuumAndBadData) {
  // 2 (aL + aR)/(g-1) = 7.48 < uR - uL = 10: the rarefactions separate, leaving vacuum.
  const RiemannProblem vacuum{{1.0, -5.0, 0.4}, {1.0, 5.0, 0.4}, kGamma};
  EXPECT_THROW(star_state(vacuum), std::invalid_argument);
  EXPECT_THROW(sample(vacuum, 0.0), std::invalid_argument);
  EXPECT_THROW(star_state({{0.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, kGamma}), std::invalid_argument);
  EXPECT_THROW(star_state({{1.0, 0.0, -1.0}, {1.0, 0.0, 1.0}, kGamma}), std::invalid_argument);
  EXPECT_THROW(star_state({{1.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, 1.0}), std::invalid_argument);
}

// ------------------------------------------------------------------ Sedov blast

constexpr double kFiveThirds = 5.0 / 3.0;

double xi0(int j, double g) { return shock_radius({j, g, 1.0, 1.0}, 1.0); }

TEST(Sedov, EnergyConstantMatchesKammTimmes) {
  // Kamm & Timmes' table for spherical blasts: alpha = 0.8511 (gamma = 1.4) and 0.4936
  // (gamma = 5/3), 4 digits, so within 0.5e-4; xi0 = alpha^(-1/5) then is 1.0328 and
  // 1.1517 to the same half unit.
  EXPECT_NEAR(sedov_alpha({3, 1.4, 1.0, 1.0}), 0.8511, 0.5e-4);
  EXPECT_NEAR(sedov_alpha({3, kFiveThirds, 1.0, 1.0}), 0.4936, 0.5e-4);
  EXPECT_NEAR(xi0(3, 1.4), 1.0328, 0.5e-4);
  EXPECT_NEAR(xi0(3, kFiveThirds), 1.1517, 0.5e-4);
  // R scales as (E t^2 / rho0)^(1/(j+2)) (exact up to round-off in pow).
  const SedovProblem sp{3, 1.4, 2.0, 5.0};
  EXPECT_NEAR(shock_radius(sp, 3.0), xi0(3, 1.4) * std::pow(5.0 * 9.0 / 2.0, 0.2), 1e-14);
}

TEST(Sedov, PostShockStateIsTheStrongShockJump) {
  // Just behind the shock (r = R (1 - 1e-12), on the profile, not the r = R shortcut):
  // rho = rho0 (g+1)/(g-1), u = 2/(g+1) dR/dt, P = 2/(g+1) rho0 (dR/dt)^2. The profile's
  // slope is O(1) in r/R, so 1e-12 of R moves it by ~1e-11; 1e-9 relative covers that.
  for (int j : {1, 2, 3}) {
    for (double g : {1.4, kFiveThirds}) {
      const SedovProblem sp{j, g, 1.3, 0.7};
      const double t = 0.4;
      const double R = shock_radius(sp, t);
      const double Rdot = 2.0 / (j + 2.0) * R / t;
      const SedovState s = sedov_state(sp, R * (1.0 - 1e-12), t);
      EXPECT_NEAR(s.rho, sp.rho0 * (g + 1.0) / (g - 1.0), 1e-9 * s.rho) << j << " " << g;
      EXPECT_NEAR(s.u, 2.0 / (g + 1.0) * Rdot, 1e-9 * s.u) << j << " " << g;
      EXPECT_NEAR(s.P, 2.0 / (g + 1.0) * sp.rho0 * Rdot * Rdot, 1e-9 * s.P) << j << " " << g;
      const SedovState ahead = sedov_state(sp, R * (1.0 + 1e-12), t);
      EXPECT_EQ(ahead.rho, sp.rho0);
      EXPECT_EQ(ahead.u, 0.0);
      EXPECT_EQ(ahead.P, 0.0);
    }
  }
}

TEST(Sedov, ProfileHoldsTheBlastEnergy) {
  // Integrate rho u^2/2 + P/(g-1) over 0 < r < R (4 pi r^2 dr, 2 pi r dr, dr) by Simpson's
  // rule on 2000 intervals, independently of the library's own quadrature. The integrand
  // is smooth up to the shock and behaves as a high power of r at the centre, so Simpson
  // is accurate to ~1e-10 here (measured); 1e-8 relative, tighter than the 1e-4 an SPH
  // comparison needs, still leaves a hundredfold margin and catches an alpha off by 1e-8.
  const double pi = std::numbers::pi;
  for (int j : {1, 2, 3}) {
    for (double g : {1.4, kFiveThirds}) {
      const SedovProblem sp{j, g, 0.8, 2.5};
      const double t = 1.7;
      const double R = shock_radius(sp, t);
      const auto density = [&](double r) {
        const SedovState s = sedov_state(sp, r, t);
        const double measure = j == 1 ? 1.0 : (j == 2 ? 2.0 * pi * r : 4.0 * pi * r * r);
        return (0.5 * s.rho * s.u * s.u + s.P / (g - 1.0)) * measure;
      };
      const int n = 2000;
      const double h = R / n;
      double sum = density(0.0) + density(R);
      for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * density(i * h);
      EXPECT_NEAR(sum * h / 3.0, sp.E, 1e-8 * sp.E) << j << " " << g;
    }
  }
}

TEST(Sedov, DensityRisesMonotonicallyToTheShock) {
  for (int j : {1, 2, 3}) {
    for (double g : {1.4, kFiveThirds}) {
      const SedovProblem sp{j, g, 1.0, 1.0};
      const double R = shock_radius(sp, 1.0);
      double previous = -1.0;
      for (int i = 0; i <= 1000; ++i) {
        const SedovState s = sedov_state(sp, R * i / 1000.0, 1.0);
        ASSERT_TRUE(std::isfinite(s.rho) && std::isfinite(s.u) && std::isfinite(s.P));
        EXPECT_GE(s.rho, previous) << j << " " << g << " " << i;
        previous = s.rho;
      }
    }
  }
}

TEST(Sedov, CentreIsTheLimit) {
  // rho -> 0 and u -> 0 at the centre while P stays finite (the core is hot and empty):
  // r = 0 returns the limit, tiny r approaches it continuously and never gives NaN.
  for (int j : {1, 2, 3}) {
    for (double g : {1.4, kFiveThirds, 1.05}) {
      const SedovProblem sp{j, g, 1.0, 1.0};
      const double R = shock_radius(sp, 1.0);
      const SedovState c = sedov_state(sp, 0.0, 1.0);
      EXPECT_EQ(c.rho, 0.0);
      EXPECT_EQ(c.u, 0.0);
      EXPECT_GT(c.P, 0.0);
      for (double r : {1e-300, 1e-100, 1e-12 * R, 1e-6 * R}) {
        const SedovState s = sedov_state(sp, r, 1.0);
        ASSERT_TRUE(std::isfinite(s.rho) && std::isfinite(s.u) && std::isfinite(s.P)) << r;
        EXPECT_LT(s.rho, 1e-6) << j << " " << g << " " << r;  // rho ~ r^(j/(g-1)), >= r^1.5
        EXPECT_LT(s.u, 2.0 * r) << r;                         // u ~ r V / t, V < 1
        // P - P(0) ~ r^((2(g-1)+j)/(g-1)), >= r^3.5: below 1e-9 relative for r <= 1e-6 R.
        EXPECT_NEAR(s.P, c.P, 1e-9 * c.P) << j << " " << g << " " << r;
      }
    }
  }
}

TEST(Sedov, ProfileSolvesTheEulerEquations) {
  // The closed form must satisfy, between centre and shock,
  //   rho_t + u rho_r + rho (u_r + (j-1) u/r) = 0,  u_t + u u_r + P_r/rho = 0,
  //   (P_t + u P_r) - g P/rho (rho_t + u rho_r) = 0  (adiabatic flow),
  // checked with central differences of step 1e-5 R (and 1e-5 t). Measured residuals, as
  // fractions of the sum of the magnitudes of each equation's terms, are <= 3e-8 (the
  // truncation error where rho is small and steep, spherical gamma = 1.4 at 0.3 R); an
  // exponent perturbed by 1e-4 relative gives 5e-5 or more. 1e-6 sits between the two.
  for (int j : {1, 2, 3}) {
    for (double g : {1.4, kFiveThirds}) {
      const SedovProblem sp{j, g, 1.0, 1.0};
      const double t = 1.0;
      const double R = shock_radius(sp, t);
      for (double frac : {0.3, 0.6, 0.9}) {
        const double r = frac * R, hr = 1e-5 * R, ht = 1e-5 * t;
        const SedovState c = sedov_state(sp, r, t);
        const SedovState rp = sedov_state(sp, r + hr, t), rm = sedov_state(sp, r - hr, t);
        const SedovState tp = sedov_state(sp, r, t + ht), tm = sedov_state(sp, r, t - ht);
        const double rho_r = (rp.rho - rm.rho) / (2 * hr), rho_t = (tp.rho - tm.rho) / (2 * ht);
        const double u_r = (rp.u - rm.u) / (2 * hr), u_t = (tp.u - tm.u) / (2 * ht);
        const double P_r = (rp.P - rm.P) / (2 * hr), P_t = (tp.P - tm.P) / (2 * ht);
        const auto relative = [](double a, double b, double cc, double d) {
          return std::abs(a + b + cc + d) /
                 (std::abs(a) + std::abs(b) + std::abs(cc) + std::abs(d));
        };
        EXPECT_LT(relative(rho_t, c.u * rho_r, c.rho * u_r, c.rho * (j - 1) * c.u / r), 1e-6)
            << "mass " << j << " " << g << " " << frac;
        EXPECT_LT(relative(u_t, c.u * u_r, P_r / c.rho, 0.0), 1e-6)
            << "momentum " << j << " " << g << " " << frac;
        EXPECT_LT(
            relative(P_t, c.u * P_r, -g * c.P / c.rho * rho_t, -g * c.P / c.rho * c.u * rho_r),
            1e-6)
            << "entropy " << j << " " << g << " " << frac;
      }
    }
  }
}

TEST(Sedov, RejectsOutOfRangeInput) {
  EXPECT_THROW(sedov_alpha({4, 1.4, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(sedov_alpha({3, 1.0, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(sedov_alpha({3, 7.0, 1.0, 1.0}), std::invalid_argument);  // vacuum case
  EXPECT_THROW(sedov_alpha({3, 2.0, 1.0, 1.0}), std::invalid_argument);  // singular case
  EXPECT_THROW(sedov_alpha({3, 1.4, 0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(shock_radius({3, 1.4, 1.0, 1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(sedov_state({3, 1.4, 1.0, 1.0}, -0.1, 1.0), std::invalid_argument);
}

}  // namespace
