// Ignition and Growth (ignition_growth.hpp) and the Chapman-Jouguet state (detonation.hpp).
//
// Rate hand values were computed independently of this code with /usr/bin/python3 from
// Eqs. 2.52-2.54 and Table 2.2, e.g. for mu = 1.4, P = 10 GPa, F = 0.05:
//   I, b, a, X = 1.4e6, 0.667, 0.2669, 4.0;  ign = I*(1-F)**b*(mu-1-a)**X
//   G1, c, d, y = 0.37, 0.667, 0.667, 2.0;  g1 = G1*(1-F)**c*F**d*P**y
//   G2, e, g, z = 0.0148, 0.667, 0.667, 3.0; g2 = G2*(1-F)**e*F**g*P**z
// printed with "%.17g".
#include "src/materials/detonation.hpp"
#include "src/materials/eos.hpp"
#include "src/materials/hugoniot.hpp"
#include "src/materials/ignition_growth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

// Counts heap allocations, to check that integrate_burn allocates nothing.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace ignis::materials;

double rel_diff(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// ---------------------------------------------------------------------------------------
// Rates. The hand values and the code evaluate the same pow expressions; libm's pow is
// correctly rounded or within an ulp or two, so 1e-13 relative covers the differences.

constexpr double kRateTol = 1e-13;

void expect_terms(const RateTerms& t, double ign, double g1, double g2) {
  EXPECT_NEAR(t.ignition, ign, kRateTol * ign);
  EXPECT_NEAR(t.growth1, g1, kRateTol * g1);
  EXPECT_NEAR(t.growth2, g2, kRateTol * g2);
  EXPECT_NEAR(t.total(), ign + g1 + g2, kRateTol * (ign + g1 + g2));
}

TEST(BurnRate, UnburntShockedExplosiveOnlyIgnites) {
  // F = 0 must ignite (0 <= F); both growth terms carry F^d, F^g and vanish.
  const IgnitionGrowth ig = hns4_ignition_growth();
  expect_terms(burn_rate_terms(ig, 1.4, 10.0, 0.0), 439.37997274093846, 0.0, 0.0);
}

TEST(BurnRate, AllThreeTermsBelowF0max) {
  const IgnitionGrowth ig = hns4_ignition_growth();
  expect_terms(burn_rate_terms(ig, 1.4, 10.0, 0.05), 424.60186978777023, 4.8479302380737996,
               1.9391720952295199);
  EXPECT_NEAR(burn_rate(ig, 1.4, 10.0, 0.05),
              424.60186978777023 + 4.8479302380737996 + 1.9391720952295199, 1e-10);
}

TEST(BurnRate, OnlyGrowthAboveF0max) {
  const IgnitionGrowth ig = hns4_ignition_growth();
  expect_terms(burn_rate_terms(ig, 1.4, 10.0, 0.5), 0.0, 14.676676099036143, 5.8706704396144564);
  // At P = 25 GPa the two growth terms are equal at F = 0.95 (0.37 P^2 = 0.0148 P^3).
  expect_terms(burn_rate_terms(ig, 1.3, 25.0, 0.95), 0.0, 30.29956398796126, 30.299563987961257);
}

TEST(BurnRate, NoIgnitionAtOrBelowTheCompressionThreshold) {
  const IgnitionGrowth ig = hns4_ignition_growth();
  expect_terms(burn_rate_terms(ig, 1.2, 10.0, 0.05), 0.0, 4.8479302380737996, 1.9391720952295199);
  EXPECT_EQ(burn_rate_terms(ig, 1.0 + ig.a, 10.0, 0.0).ignition, 0.0);  // mu > 1 + a, strict
  EXPECT_EQ(burn_rate(ig, 1.2, 10.0, 0.0), 0.0);  // nothing at all without ignition at F = 0
}

TEST(BurnRate, NoGrowthWithoutPositivePressure) {
  const IgnitionGrowth ig = hns4_ignition_growth();
  expect_terms(burn_rate_terms(ig, 1.4, 0.0, 0.05), 424.60186978777023, 0.0, 0.0);
  expect_terms(burn_rate_terms(ig, 1.4, -1.0, 0.05), 424.60186978777023, 0.0, 0.0);
}

TEST(BurnRate, ConditionsAtTheLimits) {
  const IgnitionGrowth ig = hns4_ignition_growth();
  EXPECT_EQ(burn_rate_terms(ig, 1.4, 10.0, ig.F0max).ignition, 0.0);  // F < F0max, strict
  EXPECT_GT(burn_rate_terms(ig, 1.4, 10.0, std::nextafter(ig.F0max, 0.0)).ignition, 0.0);
  EXPECT_EQ(burn_rate(ig, 1.4, 10.0, 1.0), 0.0);  // fully reacted
  EXPECT_EQ(hns4_ignition_growth(0.21).F0max, 0.21);
}

// ---------------------------------------------------------------------------------------
// Constant-volume explosion: unreacted HNS-IV shocked from rest (P0 = 0) to mu = 1.4 (9.18 GPa),
// then held at that rho and e while F goes from 0 to 1 and P rises to the products' 20.19 GPa.

struct Explosion {
  IgnitionGrowth ig = hns4_ignition_growth();
  HnsEos h = hns4(EnergyForm::standard, LowDensityCorrection::power);
  double rho = 0, e = 0, mu = 1.4;

  Explosion() {
    const PressureFn P = [this](double r, double en) { return state(h.unreacted, r, en).P; };
    const double e0 = energy_at_pressure(h.unreacted, h.unreacted.rho0, 0.0);
    const ShockState s = hugoniot_at_density(P, h.unreacted.rho0, e0, 0.0, mu * h.unreacted.rho0);
    rho = s.rho;
    e = s.e;
  }
};

// Reference: RK4 with step href on dF/dt = R(F), written here from burn_rate_terms and
// mixture_pressure. The ignition switch-off at F0max is located as an event (bisection on
// the length of the RK4 step from the last state below it), so the reference does not
// carry the O(h) error of stepping over a discontinuity. Stage values past 1 are clamped
// in R only, where (1 - F)^c is undefined and the rate is zero.
class Reference {
 public:
  explicit Reference(const Explosion& x) : x_(x) {}

  std::vector<double> solve(const std::vector<double>& times, double href) const {
    std::vector<double> F_at;
    double t = 0.0, F = 0.0;
    bool ignition = x_.mu > 1.0 + x_.ig.a;
    for (const double t_out : times) {
      while (t < t_out) {
        const double h = std::min(href, t_out - t);
        const double F1 = rk4(F, h, ignition);
        if (ignition && F1 >= x_.ig.F0max) {
          const double tau = event_time(F, h);
          t += tau;
          F = x_.ig.F0max;
          ignition = false;
          continue;
        }
        F = std::min(F1, 1.0);
        t = h == href ? t + h : t_out;
      }
      F_at.push_back(F);
    }
    return F_at;
  }

 private:
  double rate(double F, bool ignition) const {
    F = std::clamp(F, 0.0, 1.0);
    const RateTerms r = burn_rate_terms(x_.ig, x_.mu, mixture_pressure(x_.h, x_.rho, x_.e, F), F);
    // Ignition's own formula on its side of the event, whatever F the stage reaches.
    const double ign =
        ignition ? x_.ig.I * std::pow(1.0 - F, x_.ig.b) * std::pow(x_.mu - 1.0 - x_.ig.a, x_.ig.X)
                 : 0.0;
    return ign + r.growth1 + r.growth2;
  }
  double rk4(double F, double h, bool ignition) const {
    const double k1 = rate(F, ignition), k2 = rate(F + 0.5 * h * k1, ignition);
    const double k3 = rate(F + 0.5 * h * k2, ignition), k4 = rate(F + h * k3, ignition);
    return F + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  double event_time(double F, double h) const {
    double lo = 0.0, hi = h;
    for (int i = 0; i < 200 && hi - lo > 1e-16 * h; ++i) {
      const double mid = 0.5 * (lo + hi);
      (rk4(F, mid, true) < x_.ig.F0max ? lo : hi) = mid;
    }
    return hi;
  }
  const Explosion& x_;
};

std::vector<double> sample_times() {
  std::vector<double> t;
  for (int k = 1; k <= 15; ++k) t.push_back(0.002 * k);  // F ~ 0.1 at 0.002, 1 at 0.03 us
  return t;
}

// Max |F - F_ref| over the sample times (all multiples of every dt used), hydro steps dt.
double max_error(const Explosion& x, const std::vector<double>& ref, double dt, int n_sub_max,
                 F0maxCrossing crossing) {
  const std::vector<double> times = sample_times();
  double F = 0.0, err = 0.0;
  std::size_t k = 0;
  const long n_steps = std::lround(times.back() / dt);
  for (long i = 1; i <= n_steps; ++i) {
    F = integrate_burn(x.ig, x.h, x.rho, x.e, F, dt, n_sub_max, crossing).F;
    if (std::abs(i * dt - times[k]) < 1e-9 * dt) err = std::max(err, std::abs(F - ref[k++]));
  }
  return err;
}

const std::vector<double>& reference_solution() {
  static const std::vector<double> ref = Reference(Explosion()).solve(sample_times(), 5e-7);
  return ref;
}

TEST(ConstantVolumeExplosion, ReferenceIsConverged) {
  // RK4 at 1e-6 and 5e-7 us agree to 3.4e-10 (the F^(2/3) start and the (1-F)^(2/3) end
  // lower RK4's order); 1e-8 bounds the reference error far below the 1e-4 errors of the
  // integrator tested against it.
  const Explosion x;
  const std::vector<double> coarse = Reference(x).solve(sample_times(), 1e-6);
  const std::vector<double>& fine = reference_solution();
  for (std::size_t k = 0; k < fine.size(); ++k) EXPECT_NEAR(coarse[k], fine[k], 1e-8) << k;
  EXPECT_GT(fine.front(), x.ig.F0max);  // the sample times cover ignition, growth, burn-out
  EXPECT_LT(fine[12], 0.999);
  EXPECT_EQ(fine.back(), 1.0);
}

// Second order is what the midpoint predictor-corrector gives on a smooth rate; landing on
// F0max keeps it. Measured (max over the 15 times, dt = 1e-3, 5e-4, 2.5e-4 us):
//   n_sub_max = 1:   2.11e-3, 4.76e-4, 1.18e-4  (ratios 4.4, 4.0; order 2.08)
//   n_sub_max = 100: 2.28e-3, 3.21e-4, 1.19e-4  (ratios 7.1, 2.7; order 2.13)
// The sub-stepped errors halve less regularly: Eq. 4.2 sets the sub-step lengths by
// dF ~ 1/N_sub,max, not by dt, and its error is dominated by the burn-out near F = 1, where
// dF/dt -> 0 makes 1/(N dF/dt) long and the sub-steps fall back to the rest of the hydro
// step. Asserted: every halving gains more than first order would (2), and the order over
// both halvings is at least 1.7.
void expect_second_order(int n_sub_max) {
  const Explosion x;
  const std::vector<double>& ref = reference_solution();
  const double e1 = max_error(x, ref, 1e-3, n_sub_max, F0maxCrossing::land);
  const double e2 = max_error(x, ref, 5e-4, n_sub_max, F0maxCrossing::land);
  const double e3 = max_error(x, ref, 2.5e-4, n_sub_max, F0maxCrossing::land);
  const double order = std::log2(e1 / e3) / 2.0;
  std::printf("n_sub_max = %d: errors %.3e %.3e %.3e, ratios %.2f %.2f, order %.2f\n", n_sub_max,
              e1, e2, e3, e1 / e2, e2 / e3, order);
  EXPECT_GT(e1 / e2, 2.0);
  EXPECT_GT(e2 / e3, 2.0);
  EXPECT_GE(order, 1.7);
  EXPECT_LT(e3, 2e-4);  // measured 1.2e-4 for both
}

TEST(ConstantVolumeExplosion, ReferenceAlgorithmConvergesAtSecondOrder) { expect_second_order(1); }
TEST(ConstantVolumeExplosion, SubSteppedConvergesAtSecondOrder) { expect_second_order(100); }

TEST(ConstantVolumeExplosion, SteppingOverF0maxDoesNotConverge) {
  // Without landing the ignition phase ends anywhere within one step of F0max, and the error
  // is that offset carried through the growth phase: measured 0.17, 0.31, 0.16 at
  // dt = 1e-3, 5e-4, 2.5e-4 (n_sub_max = 1), against 1.2e-4 with landing at 2.5e-4.
  const Explosion x;
  const std::vector<double>& ref = reference_solution();
  const double over = max_error(x, ref, 2.5e-4, 1, F0maxCrossing::step_over);
  const double land = max_error(x, ref, 2.5e-4, 1, F0maxCrossing::land);
  std::printf("dt = 2.5e-4 us, n_sub_max = 1: error %.3e stepping over F0max, %.3e landing\n", over,
              land);
  EXPECT_GT(over, 100.0 * land);
}

TEST(ConstantVolumeExplosion, EndsFullyReactedAtTheProductsPressure) {
  const Explosion x;
  for (const int n_sub_max : {1, 100}) {
    double F = 0.0;
    BurnStep s;
    for (int i = 0; i < 40; ++i) {
      s = integrate_burn(x.ig, x.h, x.rho, x.e, F, 1e-3, n_sub_max);
      F = s.F;
    }
    EXPECT_EQ(s.F, 1.0) << n_sub_max;
    // F = 1 goes through the single-component formula in both: equal bit for bit.
    EXPECT_EQ(s.P, mixture_state(x.h, x.rho, x.e, 1.0).P) << n_sub_max;
    EXPECT_EQ(s.n_sub, 0);          // nothing left to react
    EXPECT_NEAR(s.P, 20.19, 0.01);  // the products at (rho, e): 20.1929 GPa (scratch run)
  }
}

TEST(IntegrateBurn, NothingReactsBelowThresholdUnburnt) {
  const Explosion x;
  const double rho = 1.2 * x.h.unreacted.rho0;  // mu < 1 + a
  const BurnStep s = integrate_burn(x.ig, x.h, rho, 0.5, 0.0, 1e-3, 100);
  EXPECT_EQ(s.F, 0.0);
  EXPECT_EQ(s.n_sub, 0);
  EXPECT_EQ(s.P, mixture_pressure(x.h, rho, 0.5, 0.0));
}

TEST(IntegrateBurn, SubStepCountWithinBoundAndNoAllocation) {
  const Explosion x;
  for (const int n_sub_max : {1, 10, 100, 1000}) {
    double F = 0.0;
    for (int i = 0; i < 30; ++i) {
      const long before = g_allocations.load();
      const BurnStep s = integrate_burn(x.ig, x.h, x.rho, x.e, F, 1e-3, n_sub_max);
      EXPECT_EQ(g_allocations.load(), before);
      EXPECT_LE(s.n_sub, n_sub_max + 1);  // +1 for the sub-step that lands on F0max
      EXPECT_GE(s.F, F);
      EXPECT_LE(s.F, 1.0);
      F = s.F;
    }
  }
}

// ---------------------------------------------------------------------------------------
// F0max landing. With the growth terms switched off (G1 = G2 = 0) the burn is pure ignition,
// dF/dt = k (1 - F)^b with k = I (mu - 1 - a)^X, exactly
//   F(t) = 1 - (1 - k (1 - b) t)^(1/(1 - b))  until F0max, reached at
//   t* = (1 - (1 - F0max)^(1 - b)) / (k (1 - b)),  and then constant.
// At mu = 1.35: k = 66.7624292609402 /us, t* = 0.0012317505483916717 us (python3).

struct PureIgnition {
  IgnitionGrowth ig = hns4_ignition_growth();
  HnsEos h = hns4(EnergyForm::standard, LowDensityCorrection::power);
  double rho = 1.35 * 1.6, e = 0.5;
  PureIgnition() { ig.G1 = ig.G2 = 0.0; }
  double run(double dt, int steps, int n_sub_max, F0maxCrossing crossing) const {
    double F = 0.0;
    for (int i = 0; i < steps; ++i) F = integrate_burn(ig, h, rho, e, F, dt, n_sub_max, crossing).F;
    return F;
  }
};

TEST(F0maxLanding, IgnitionEndsExactlyOnF0maxWhateverNsubAndDt) {
  const PureIgnition x;
  for (const double dt : {1e-3, 2.5e-4, 1e-4})
    for (const int n_sub_max : {1, 10, 100, 1000})
      EXPECT_EQ(
          x.run(dt, static_cast<int>(std::lround(0.004 / dt)), n_sub_max, F0maxCrossing::land),
          x.ig.F0max)
          << "dt " << dt << " n_sub_max " << n_sub_max;
}

TEST(F0maxLanding, SteppingOverEndsOffF0maxDependingOnNsub) {
  // The plain predictor-corrector evaluates its corrected rate past F0max, where ignition
  // is off: it stops short (dt = 1e-3, n_sub_max = 1 sticks at 0.0653, every later step's
  // midpoint being past F0max) or overshoots, by an amount that depends on n_sub_max.
  const PureIgnition x;
  std::vector<double> ends;
  for (const int n_sub_max : {1, 10, 100, 1000}) {
    ends.push_back(x.run(1e-3, 4, n_sub_max, F0maxCrossing::step_over));
    std::printf("step over F0max: dt = 1e-3 us, n_sub_max = %4d: F = %.6f (F0max = %.2f)\n",
                n_sub_max, ends.back(), x.ig.F0max);
    EXPECT_NE(ends.back(), x.ig.F0max);
  }
  EXPECT_GT(
      *std::max_element(ends.begin(), ends.end()) - *std::min_element(ends.begin(), ends.end()),
      1e-3);
}

TEST(F0maxLanding, IgnitionPhaseFollowsTheExactSolution) {
  // Before F0max the result is the integrator's own accuracy on a smooth rate. One call of
  // 0.9 t*: n_sub_max = 100 takes 8 sub-steps of dF ~ 1/100 (Eq. 4.2), error measured
  // -4.7e-7; n_sub_max = 1000 takes 73, error -4.9e-9: second order in 1/N_sub,max (the
  // ratio is 97). Bounds: twice the measured errors.
  const PureIgnition x;
  const double k = 66.7624292609402, b = x.ig.b, t_star = 0.0012317505483916717;
  const auto exact = [&](double t) {
    return 1.0 - std::pow(1.0 - k * (1.0 - b) * t, 1.0 / (1.0 - b));
  };
  EXPECT_NEAR(exact(t_star), x.ig.F0max, 1e-15);  // the hand values agree with each other
  const BurnStep before = integrate_burn(x.ig, x.h, x.rho, x.e, 0.0, 0.9 * t_star, 100);
  EXPECT_NEAR(before.F, exact(0.9 * t_star), 1e-6);
  EXPECT_LT(before.F, x.ig.F0max);
  EXPECT_NEAR(integrate_burn(x.ig, x.h, x.rho, x.e, 0.0, 0.9 * t_star, 1000).F, exact(0.9 * t_star),
              1e-8);
  const BurnStep after = integrate_burn(x.ig, x.h, x.rho, x.e, 0.0, 1.1 * t_star, 100);
  EXPECT_EQ(after.F, x.ig.F0max);
}

TEST(F0maxLanding, RealisticBurnDependsLessOnNsub) {
  // With growth on, F after 2 us-steps of 1e-3 us from F = 0 at mu = 1.4, for
  // n_sub_max = 1 ... 1000: landing removes the O(dF) offset of the ignition phase, so the
  // spread over n_sub_max is what the growth integration's own error leaves.
  const Explosion x;
  const auto spread = [&](F0maxCrossing crossing) {
    double lo = 1.0, hi = 0.0;
    for (const int n_sub_max : {1, 10, 100, 1000}) {
      double F = 0.0;
      for (int i = 0; i < 2; ++i)
        F = integrate_burn(x.ig, x.h, x.rho, x.e, F, 1e-3, n_sub_max, crossing).F;
      lo = std::min(lo, F);
      hi = std::max(hi, F);
    }
    return hi - lo;
  };
  const double land = spread(F0maxCrossing::land), over = spread(F0maxCrossing::step_over);
  std::printf("spread of F(0.002 us) over n_sub_max: %.3e landing, %.3e stepping over\n", land,
              over);
  EXPECT_LT(10.0 * land, over);
}

// ---------------------------------------------------------------------------------------
// Chapman-Jouguet state.

struct CjCase {
  EnergyForm form;
  const char* name;
};
constexpr CjCase kCjCases[] = {{EnergyForm::standard, "standard"},
                               {EnergyForm::literal, "literal"}};

// Products' Hugoniot pressure at specific volume v, through hugoniot.hpp (not detonation.cpp).
double hugoniot_P(const HnsEos& h, double e0, double P0, double v) {
  const PressureFn P = [&](double r, double e) { return state(h.reacted, r, e).P; };
  return hugoniot_at_density(P, h.unreacted.rho0, e0, P0, 1.0 / v).P;
}

TEST(ChapmanJouguet, TangencyAndSonicCondition) {
  for (const CjCase& c : kCjCases) {
    const HnsEos h = hns4(c.form, LowDensityCorrection::power);
    const double rho0 = h.unreacted.rho0;
    for (const double e0 : {0.0, energy_at_pressure(h.unreacted, rho0, 0.0)}) {
      const double P0 = mixture_pressure(h, rho0, e0, 0.0);
      const CjState s = chapman_jouguet(h, e0);
      std::printf(
          "CJ %-8s e0 = %.6f kJ/g, P0 = %+.5f GPa: D = %.5f mm/us, P = %.5f GPa, "
          "rho = %.6f g/cc, u = %.5f mm/us, e = %.5f kJ/g, c = %.5f mm/us\n",
          c.name, e0, P0, s.D, s.P, s.rho, s.u, s.e, s.c);
      // (a) Rayleigh line tangent to the Hugoniot: central difference with dv = 1e-5 v has a
      // truncation error ~1e-10 and a round-off ~1e-16 P/dv ~ 1e-11 relative to rho0^2 D^2.
      const double v = 1.0 / s.rho, dv = 1e-5 * v;
      const double dP_dv =
          (hugoniot_P(h, e0, P0, v + dv) - hugoniot_P(h, e0, P0, v - dv)) / (2 * dv);
      EXPECT_LT(rel_diff(-dP_dv, rho0 * rho0 * s.D * s.D), 1e-6) << c.name;
      // (b) Sonic behind the front: D = u + c with c from the mixture EOS at F = 1.
      const double c_products = std::sqrt(mixture_state(h, s.rho, s.e, 1.0).c2);
      EXPECT_LT(rel_diff(s.u + c_products, s.D), 1e-6) << c.name;
      // The state is on the Hugoniot and D is its minimum there (1e-3 either side in rho
      // raises D by ~1e-6 relative, D being quadratic at its minimum).
      EXPECT_LT(rel_diff(hugoniot_P(h, e0, P0, v), s.P), 1e-12);
      const PressureFn P = [&](double r, double e) { return state(h.reacted, r, e).P; };
      for (const double f : {0.999, 1.001})
        EXPECT_GT(hugoniot_at_density(P, rho0, e0, P0, f * s.rho).Us, s.D) << c.name << f;
      // Mass and momentum across the front, from the returned numbers alone.
      EXPECT_LT(rel_diff(s.rho * (s.D - s.u), rho0 * s.D), 1e-12);
      EXPECT_LT(rel_diff(s.P - P0, rho0 * s.D * s.u), 1e-12);
    }
  }
}

TEST(ChapmanJouguet, PlausibleForHns) {
  // Not a calibration: HNS at 1.6 g/cc has a measured D ~ 6.8-7.0 mm/us and P_CJ ~ 20-22 GPa.
  // The Table 2.1 products give (scratch run) standard D = 6.816, P = 20.13; literal D = 6.930,
  // P = 19.53 (e0 with P0 = 0). Bounds wide enough to flag only a broken solver.
  for (const CjCase& c : kCjCases) {
    const HnsEos h = hns4(c.form, LowDensityCorrection::power);
    const CjState s = chapman_jouguet(h, energy_at_pressure(h.unreacted, h.unreacted.rho0, 0.0));
    EXPECT_GT(s.D, 6.5) << c.name;
    EXPECT_LT(s.D, 7.3) << c.name;
    EXPECT_GT(s.P, 17.0) << c.name;
    EXPECT_LT(s.P, 24.0) << c.name;
  }
}

}  // namespace
