// Equations of state (eos.hpp) and shock states (hugoniot.hpp) against hand values,
// finite differences along isentropes, the report's formulas and exact Hugoniots.
//
// Hand values were computed independently of this code with /usr/bin/python3 and mpmath
// at 30 digits from the formulas of the report (Eqs. 2.37, 2.39, A.6, A.20, A.26, A.27),
// e.g. for Kapton at eta = 0.2:
//   r0, C0, g0, s = 1.414, 2.737, 0.76, 1.41; rho = r0/(1 - 0.2)
//   G = r0*C0**2*0.2*(1 - g0*0.2/2)/(1 - s*0.2)**2
// and mu_L by mpmath.findroot of mu G'(mu) + G(mu) = 0 with G' by mpmath.diff.
#include "src/materials/eos.hpp"
#include "src/materials/hugoniot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace {

using namespace ignis::materials;

constexpr EnergyForm kForms[] = {EnergyForm::standard, EnergyForm::literal};

double rel_diff(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// dP/drho along an isentrope: de/drho = P/rho^2 integrated by RK4 from (rho, e) to
// rho -/+ delta, then a central difference. delta = 1e-5 rho keeps the truncation error
// (~ delta^2 P''' / 6, with P''' up to ~1e3 P' for exp(-11.5/mu)) near 1e-8 relative and
// the round-off (~1e-16 P / delta) near 1e-10; RK4 with 8 steps is exact to round-off here.
template <class PFn>
double isentrope_dP_drho(const PFn& P, double rho, double e) {
  const double delta = 1e-5 * rho;
  const auto integrate = [&](double to) {
    const int n = 8;
    const double h = (to - rho) / n;
    double r = rho, y = e;
    const auto f = [&](double rr, double yy) { return P(rr, yy) / (rr * rr); };
    for (int i = 0; i < n; ++i) {
      const double k1 = f(r, y);
      const double k2 = f(r + 0.5 * h, y + 0.5 * h * k1);
      const double k3 = f(r + 0.5 * h, y + 0.5 * h * k2);
      const double k4 = f(r + h, y + h * k3);
      y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      r += h;
    }
    return P(to, y);
  };
  return (integrate(rho + delta) - integrate(rho - delta)) / (2.0 * delta);
}

// c^2 of order 1-100 (km/s)^2; the floor of 1 (km/s)^2 in the scale keeps states where c^2
// crosses zero from demanding a relative accuracy the difference cannot give.
void expect_c2_matches_isentrope(double c2, double fd, const char* what, double rho, double e) {
  EXPECT_LE(std::abs(c2 - fd), 1e-6 * std::max(std::abs(fd), 1.0))
      << what << " rho=" << rho << " e=" << e << " c2=" << c2 << " fd=" << fd;
}

// ---------------------------------------------------------------------------- Kapton

TEST(Kapton, AtRestAtRho0HasZeroPressure) {
  for (EnergyForm f : kForms) {
    const MieGruneisen k = kapton(f);
    EXPECT_EQ(state(k, k.rho0, 0.0).P, 0.0);  // eta = 0 exactly: G = 0 and e = 0
  }
}

TEST(Kapton, HandValuesAtEta02) {
  const double rho = 1.7675;  // 1.414 / (1 - 0.2)
  // Python/mpmath: G = 3.79710041844181842, dG/drho = 14.6364138073949109 (mpmath.diff),
  // P(e = 1.5) = G + K 1.5 with K = 0.76 * 1.7675 (literal), 0.76 * 1.414 (standard).
  // 1e-13: G is a handful of roundings from the decimal inputs; rho = 1.7675 itself is
  // rounded, which shifts eta by ~1e-16.
  const EosTerms lit = terms(kapton(EnergyForm::literal), rho);
  const EosTerms std_ = terms(kapton(EnergyForm::standard), rho);
  for (const EosTerms& t : {lit, std_}) {
    EXPECT_LT(rel_diff(t.G, 3.79710041844181842), 1e-13);
    EXPECT_LT(rel_diff(t.dG_drho, 14.6364138073949109), 1e-13);
  }
  EXPECT_LT(rel_diff(lit.K, 1.3433), 1e-15);
  EXPECT_EQ(lit.dK_drho, 0.76);
  EXPECT_LT(rel_diff(std_.K, 1.07464), 1e-15);
  EXPECT_EQ(std_.dK_drho, 0.0);
  EXPECT_LT(rel_diff(state(kapton(EnergyForm::literal), rho, 1.5).P, 5.81205041844181842), 1e-13);
  EXPECT_LT(rel_diff(state(kapton(EnergyForm::standard), rho, 1.5).P, 5.40906041844181842),
            1e-13);
}

TEST(Kapton, RejectsDensityBeyondCompressionLimit) {
  const MieGruneisen k = kapton(EnergyForm::standard);
  const double rho_limit = k.rho0 / (1.0 - 1.0 / k.s);  // 1 - s eta = 0
  EXPECT_THROW(terms(k, rho_limit * 1.01), std::domain_error);
  EXPECT_NO_THROW(terms(k, rho_limit * 0.99));
  EXPECT_NO_THROW(terms(k, 0.5 * k.rho0));  // expansion: its own branch
}

TEST(Kapton, LinearExpansionBranchIsContinuousAtRho0) {
  // Both branches have G(rho0) = 0 and dG/drho(rho0) = C0^2; the jump is only in the
  // second derivative, so P and c^2 agree to round-off on either side of rho0.
  for (EnergyForm f : kForms) {
    const MieGruneisen k = kapton(f);
    const double below = k.rho0 * (1 - 1e-12), above = k.rho0 * (1 + 1e-12);
    EXPECT_NEAR(state(k, below, 0.7).P, state(k, above, 0.7).P, 1e-10);
    EXPECT_NEAR(state(k, below, 0.7).c2, state(k, above, 0.7).c2, 1e-9);
    EXPECT_NEAR(terms(k, below).dG_drho, k.C0 * k.C0, 1e-9);
  }
}

TEST(Kapton, LinearExpansionKeepsSoundSpeedRealWhereEq237DoesNot) {
  // The state a 25 um flyer's rear-surface particle reached at d/dx = 640 with SAD 0.1:
  // rho = 0.8874, e = 0.828. Eq. 2.37 extended into tension gives c^2 < 0 there; the
  // linear branch gives c^2 = C0^2 + gamma0 rho0 P / rho^2 (standard form), by hand
  // P = 1.414 * 2.737^2 * (0.8874/1.414 - 1) + 0.76 * 1.414 * 0.828 = -3.9094... + 0.8898.
  MieGruneisen k = kapton(EnergyForm::standard);
  const double rho = 0.8874, e = 0.828;
  const double P = 1.414 * 2.737 * 2.737 * (rho / 1.414 - 1.0) + 0.76 * 1.414 * e;
  EXPECT_NEAR(state(k, rho, e).P, P, 1e-12);
  EXPECT_NEAR(state(k, rho, e).c2, 2.737 * 2.737 + 0.76 * 1.414 * P / (rho * rho), 1e-12);
  EXPECT_GT(state(k, rho, e).c2, 0.0);
  k.linear_expansion = false;
  EXPECT_LT(state(k, rho, e).c2, 0.0);
}

TEST(Kapton, SoundSpeedMatchesIsentrope) {
  for (EnergyForm f : kForms) {
    const MieGruneisen k = kapton(f);
    const auto P = [&](double r, double e) { return state(k, r, e).P; };
    // Not at rho0 itself: the expansion branch meets Eq. 2.37 there with a jump in d2P/drho2,
    // which a central difference straddling it cannot resolve.
    for (double mu : {0.7, 0.9, 0.999, 1.001, 1.2, 1.6})
      for (double e : {0.0, 0.5, 1.0, 3.0}) {
        const double rho = mu * k.rho0;
        expect_c2_matches_isentrope(state(k, rho, e).c2, isentrope_dP_drho(P, rho, e), "Kapton",
                                    rho, e);
      }
  }
}

// ---------------------------------------------------------------------------- HNS-IV JWL

TEST(Hns, UnreactedAtRestAtRho0) {
  // Python/mpmath: G(1) = 3.318e4 (1 - 0.5675/11.5) e^-11.5 - 2.5154 (1 - 0.5675/1.15) e^-1.15
  //              = -0.0838985354764823416. 1e-13: two exponentials and a few products.
  for (EnergyForm f : kForms) {
    const Jwl u = hns4_unreacted(f);
    const double P = state(u, u.rho0, 0.0).P;
    EXPECT_NEAR(P, -0.0839, 5e-5);  // the report's "about -0.08 GPa", to 4 digits
    EXPECT_LT(rel_diff(P, -0.0838985354764823416), 1e-13);
  }
}

TEST(Hns, EnergyAtZeroPressureAtRho0) {
  // e0 = -G(1) / (omega rho0) = 0.0923992681459056626 kJ/g (Python/mpmath); K(rho0) is the
  // same in both forms. The pressure at e0 is a cancellation of two 0.084 GPa numbers: a
  // rounding of each leaves at most ~3e-17 GPa.
  for (EnergyForm f : kForms) {
    const Jwl u = hns4_unreacted(f);
    const double e0 = energy_at_pressure(u, u.rho0, 0.0);
    EXPECT_LT(rel_diff(e0, 0.0923992681459056626), 1e-13);
    EXPECT_NEAR(state(u, u.rho0, e0).P, 0.0, 1e-16);
  }
  const Jwl u = hns4_unreacted(EnergyForm::standard);
  std::printf("HNS-IV unreacted at rho0: P(e=0) = %.10f GPa, e0(P=0) = %.10f kJ/g\n",
              state(u, u.rho0, 0.0).P, energy_at_pressure(u, u.rho0, 0.0));
}

TEST(Hns, EnergyAtPressureInvertsState) {
  // 1e-13 relative: one subtraction and one division of numbers of order 1-10 GPa.
  for (EnergyForm f : kForms)
    for (const Jwl& j : {hns4_unreacted(f), hns4_reacted(f)})
      for (double mu : {0.9, 1.3}) {
        const double rho = mu * j.rho0;
        const double e = energy_at_pressure(j, rho, 5.0);
        EXPECT_LT(rel_diff(state(j, rho, e).P, 5.0), 1e-13);
      }
}

TEST(Hns, AnalyticDerivativeOfG) {
  // Eq. A.6 against a central difference with step 1e-6: truncation ~1e-12 G''', round-off
  // ~1e-16 |G| / 1e-6; 1e-7 relative covers both.
  for (const Jwl& j : {hns4_unreacted(EnergyForm::standard), hns4_reacted(EnergyForm::standard)})
    for (double mu : {0.5, 0.85, 1.0, 1.7}) {
      const double h = 1e-6;
      const double fd = (jwl_G(j, mu + h) - jwl_G(j, mu - h)) / (2.0 * h);
      EXPECT_NEAR(jwl_dG_dmu(j, mu), fd, 1e-7 * std::max(std::abs(fd), 1.0)) << mu;
    }
}

// ---------------------------------------------------------------------------- low density

TEST(LowDensity, PowerCorrectionMuL) {
  const Jwl u = with_power_correction(hns4_unreacted(EnergyForm::standard));
  EXPECT_NEAR(u.mu_L, 0.850, 5e-4);  // the report's value, quoted to 3 decimals
  // Python/mpmath root of mu G' + G: 0.850247857653549663. 1e-12: Newton converged to
  // 1e-13 relative, the analytic Q' only steers it.
  EXPECT_LT(rel_diff(u.mu_L, 0.850247857653549663), 1e-12);
  EXPECT_LT(std::abs(jwl_Q(u, u.mu_L)), 1e-12);
  // Q = mu (mu G' + k G): its root is where the slope of G_L = G(mu_L) mu_L/mu matches.
  EXPECT_NEAR(jwl_dG_dmu(u, u.mu_L), -jwl_G(u, u.mu_L) / u.mu_L, 1e-12);
  std::printf("mu_L (power, k = 1) = %.15f\n", u.mu_L);
}

TEST(LowDensity, ExponentialCorrectionConstants) {
  // Python/mpmath at mu_L = 0.85: G = -0.335139238658370187, G' = 0.391435213759466937,
  // R_L = G'/G = -1.16797786891938069, A_L = G exp(-R_L mu_L) = -0.904450224024711695.
  // 1e-13: a few exponentials and divisions.
  const Jwl u = with_exponential_correction(hns4_unreacted(EnergyForm::standard), 0.85);
  EXPECT_EQ(u.mu_L, 0.85);
  EXPECT_LT(rel_diff(u.R_L, -1.16797786891938069), 1e-13);
  EXPECT_LT(rel_diff(u.A_L, -0.904450224024711695), 1e-13);
}

// The jump across mu_L, measured between mu_L (1 -/+ 1e-12): the smooth variation over
// that interval is ~1e-12 |d ln f / d ln mu| (~1e-11 here), so 1e-9 is a real jump.
void expect_continuous_at_mu_L(const Jwl& j) {
  const double rho_L = j.mu_L * j.rho0;
  const double below = rho_L * (1.0 - 1e-12), above = rho_L * (1.0 + 1e-12);
  const EosTerms lo = terms(j, below), hi = terms(j, above);
  EXPECT_LT(rel_diff(lo.G, hi.G), 1e-9);
  EXPECT_LT(rel_diff(lo.dG_drho, hi.dG_drho), 1e-9);
  for (double e : {0.0, 1.0, 3.0})
    EXPECT_LT(rel_diff(state(j, below, e).c2, state(j, above, e).c2), 1e-9) << e;
  // And the branch below is really the correction, not the JWL.
  const double mu = 0.5;
  EXPECT_GT(rel_diff(terms(j, mu * j.rho0).G, jwl_G(j, mu)), 1e-2);
}

TEST(LowDensity, PowerCorrectionContinuousAtMuL) {
  for (EnergyForm f : kForms) expect_continuous_at_mu_L(with_power_correction(hns4_unreacted(f)));
}

TEST(LowDensity, ExponentialCorrectionContinuousAtMuL) {
  for (EnergyForm f : kForms)
    expect_continuous_at_mu_L(with_exponential_correction(hns4_unreacted(f), 0.85));
}

TEST(LowDensity, PowerCorrectionKeepsSoundSpeedReal) {
  // Appendix A.1: uncorrected unreacted HNS-IV has c^2 < 0 at mu ~ 0.7 and e = 0.
  for (EnergyForm f : kForms) {
    const Jwl raw = hns4_unreacted(f);
    EXPECT_LT(state(raw, 0.7 * raw.rho0, 0.0).c2, 0.0);
    const Jwl u = with_power_correction(raw);
    for (double mu = 0.05; mu < u.mu_L; mu += 0.05)
      for (double e : {0.0, 1.0}) EXPECT_GT(state(u, mu * u.rho0, e).c2, 0.0) << mu << " " << e;
  }
}

TEST(LowDensity, ExponentialCorrectionStandardFormLosesSoundSpeedAtLowDensity) {
  // Not in the report: with K = omega rho, c^2(e = 0) = G_L (R_L + omega/mu)/rho0, which is
  // negative for mu < omega/|R_L| = 0.486 (G_L < 0, R_L = -1.168). The literal form gives
  // G_L (R_L + omega)/rho0 > 0. Characterised here so a change in it is noticed.
  const Jwl s = with_exponential_correction(hns4_unreacted(EnergyForm::standard), 0.85);
  const Jwl l = with_exponential_correction(hns4_unreacted(EnergyForm::literal), 0.85);
  EXPECT_GT(state(s, 0.55 * s.rho0, 0.0).c2, 0.0);
  EXPECT_LT(state(s, 0.40 * s.rho0, 0.0).c2, 0.0);
  for (double mu = 0.05; mu < 0.85; mu += 0.05) EXPECT_GT(state(l, mu * l.rho0, 0.0).c2, 0.0);
}

// ---------------------------------------------------------------------------- sound speed

TEST(SoundSpeed, SingleComponentsMatchIsentrope) {
  for (EnergyForm f : kForms) {
    const Jwl corrected[] = {with_power_correction(hns4_unreacted(f)),
                             with_exponential_correction(hns4_unreacted(f), 0.85)};
    const Jwl u = hns4_unreacted(f), r = hns4_reacted(f);
    for (double mu : {0.9, 1.0, 1.2, 1.6}) {
      for (double e : {0.0, 1.0, 3.0}) {
        const double rho = mu * u.rho0;
        const auto Pu = [&](double rr, double ee) { return state(u, rr, ee).P; };
        expect_c2_matches_isentrope(state(u, rho, e).c2, isentrope_dP_drho(Pu, rho, e),
                                    "unreacted", rho, e);
      }
      for (double e : {-3.0, -1.0, 0.0, 1.0, 3.0}) {
        const double rho = mu * r.rho0;
        const auto Pr = [&](double rr, double ee) { return state(r, rr, ee).P; };
        expect_c2_matches_isentrope(state(r, rho, e).c2, isentrope_dP_drho(Pr, rho, e),
                                    "reacted", rho, e);
      }
    }
    for (const Jwl& c : corrected)  // well inside the corrected branch
      for (double mu : {0.5, 0.7})
        for (double e : {0.0, 1.0, 3.0}) {
          const double rho = mu * c.rho0;
          const auto P = [&](double rr, double ee) { return state(c, rr, ee).P; };
          expect_c2_matches_isentrope(state(c, rho, e).c2, isentrope_dP_drho(P, rho, e),
                                      "corrected unreacted", rho, e);
        }
  }
}

TEST(SoundSpeed, MixturesMatchIsentrope) {
  for (EnergyForm f : kForms)
    for (LowDensityCorrection corr : {LowDensityCorrection::none, LowDensityCorrection::power,
                                      LowDensityCorrection::exponential}) {
      const HnsEos h = hns4(f, corr);
      std::vector<double> mus = {0.9, 1.0, 1.2, 1.6};
      if (corr != LowDensityCorrection::none) mus.push_back(0.7);
      for (double F : {0.05, 0.3, 0.7})
        for (double mu : mus)
          for (double e : {-1.0, 0.0, 1.0, 3.0}) {
            const double rho = mu * h.unreacted.rho0;
            const auto P = [&](double rr, double ee) { return mixture_pressure(h, rr, ee, F); };
            expect_c2_matches_isentrope(mixture_state(h, rho, e, F).c2,
                                        isentrope_dP_drho(P, rho, e), "mixture", rho, e);
          }
    }
}

// The report's mixture, literally: s_i = alpha_i / (omega_i mu), P from Eq. 2.47, c^2 from
// Eq. A.14 and Eq. 2.50 (which lacks the s_i in its last sum).
struct ReportMixture {
  double P, c2_A14, c2_250;
};

ReportMixture report_mixture(const HnsEos& h, double rho, double e, double F) {
  const double rho0 = h.unreacted.rho0, mu = rho / rho0;
  const Jwl* comp[2] = {&h.unreacted, &h.reacted};
  const double alpha[2] = {1.0 - F, F};
  double S = 0, sG = 0, sdG = 0, dG = 0;
  for (int i = 0; i < 2; ++i) {
    const double s = alpha[i] / (comp[i]->omega * mu);
    S += s;
    sG += s * jwl_G(*comp[i], mu);
    sdG += s * jwl_dG_dmu(*comp[i], mu);
    dG += jwl_dG_dmu(*comp[i], mu);
  }
  const double P = (rho * e + sG) / S;
  const double first = ((2.0 * S + 1.0) * P - 2.0 * sG) / (rho * S);
  return {P, first + sdG / (rho0 * S), first + dG / (rho0 * S)};
}

TEST(SoundSpeed, LiteralFormEqualsEqA14NotEq250) {
  const HnsEos h = hns4(EnergyForm::literal, LowDensityCorrection::none);
  double max_250_diff = 0.0;
  for (double F : {0.05, 0.3, 0.7})
    for (double mu : {0.9, 1.2, 1.6})
      for (double e : {0.0, 1.0, 3.0}) {
        const double rho = mu * h.unreacted.rho0;
        const PressureSound ours = mixture_state(h, rho, e, F);
        const ReportMixture rep = report_mixture(h, rho, e, F);
        // 1e-10: the same quantity through a different arrangement of ~20 operations.
        EXPECT_LT(rel_diff(ours.P, rep.P), 1e-10) << F << " " << mu << " " << e;
        EXPECT_LT(rel_diff(ours.c2, rep.c2_A14), 1e-10) << F << " " << mu << " " << e;
        max_250_diff = std::max(max_250_diff, rel_diff(rep.c2_250, ours.c2));
      }
  const double rho = 1.2 * h.unreacted.rho0;
  const ReportMixture rep = report_mixture(h, rho, 1.0, 0.3);
  EXPECT_GT(rel_diff(rep.c2_250, mixture_state(h, rho, 1.0, 0.3).c2), 0.01);
  std::printf("Eq. 2.50 vs A.14 at F=0.3, mu=1.2, e=1: c2 %.6f vs %.6f; max rel diff %.3f\n",
              rep.c2_250, rep.c2_A14, max_250_diff);
}

TEST(SoundSpeed, EqA14OnStandardFormIsOff) {
  // PHYSICS-NOTES: A.14 is exact for the literal form only. Applied to a standard-form
  // state (its P, with the report's s_i) it misses c^2 by per cent at compressed states.
  const HnsEos h = hns4(EnergyForm::standard, LowDensityCorrection::none);
  const double rho0 = h.unreacted.rho0, rho = 1.3 * rho0, F = 0.3, e = 1.0;
  const PressureSound ours = mixture_state(h, rho, e, F);
  const double mu = rho / rho0;
  const double su = (1 - F) / (h.unreacted.omega * mu), sr = F / (h.reacted.omega * mu);
  const double S = su + sr;
  const double sG = su * jwl_G(h.unreacted, mu) + sr * jwl_G(h.reacted, mu);
  const double sdG = su * jwl_dG_dmu(h.unreacted, mu) + sr * jwl_dG_dmu(h.reacted, mu);
  const double a14 = ((2 * S + 1) * ours.P - 2 * sG) / (rho * S) + sdG / (rho0 * S);
  std::printf("standard form, F=0.3, mu=1.3, e=1: c2 = %.6f, Eq. A.14 gives %.6f (%+.2f%%)\n",
              ours.c2, a14, 100 * (a14 / ours.c2 - 1));
  EXPECT_GT(rel_diff(a14, ours.c2), 0.01);
}

// ---------------------------------------------------------------------------- mixture

TEST(Mixture, EndsEqualSingleComponents) {
  for (EnergyForm f : kForms) {
    const HnsEos h = hns4(f, LowDensityCorrection::power);
    for (double mu : {0.6, 1.0, 1.4})
      for (double e : {0.0, 2.0}) {
        const double rho = mu * h.unreacted.rho0;
        const PressureSound m0 = mixture_state(h, rho, e, 0.0), u = state(h.unreacted, rho, e);
        const PressureSound m1 = mixture_state(h, rho, e, 1.0), r = state(h.reacted, rho, e);
        EXPECT_EQ(m0.P, u.P);  // the same arithmetic: exact
        EXPECT_EQ(m0.c2, u.c2);
        EXPECT_EQ(m1.P, r.P);
        EXPECT_EQ(m1.c2, r.c2);
        // F = 1e-9: |dP/dF| and |dc2/dF| are at most ~1e3 in these units (the reacted K is
        // similar, the G differ by ~10 GPa), so the shift is < 1e-6 of the scale.
        const PressureSound eps = mixture_state(h, rho, e, 1e-9);
        EXPECT_NEAR(eps.P, u.P, 1e-6 * std::max(std::abs(u.P), 1.0));
        EXPECT_NEAR(eps.c2, u.c2, 1e-6 * std::max(std::abs(u.c2), 1.0));
        const PressureSound near1 = mixture_state(h, rho, e, 1.0 - 1e-9);
        EXPECT_NEAR(near1.P, r.P, 1e-6 * std::max(std::abs(r.P), 1.0));
        EXPECT_NEAR(near1.c2, r.c2, 1e-6 * std::max(std::abs(r.c2), 1.0));
      }
  }
}

TEST(Mixture, ComponentsShareThePressure) {
  // Pressure equilibrium: e_i = (P - G_i)/K_i at the mixture P recomposes e. 1e-12: a few
  // operations on numbers of order 1-10.
  const HnsEos h = hns4(EnergyForm::standard, LowDensityCorrection::power);
  const double rho = 1.25 * h.unreacted.rho0, e = 1.5, F = 0.4;
  const double P = mixture_pressure(h, rho, e, F);
  const double eu = energy_at_pressure(h.unreacted, rho, P);
  const double er = energy_at_pressure(h.reacted, rho, P);
  EXPECT_NEAR((1 - F) * eu + F * er, e, 1e-12);
}

// ---------------------------------------------------------------------------- Hugoniot

PressureFn pressure_of(const MieGruneisen& m) {
  return [m](double rho, double e) { return state(m, rho, e).P; };
}
PressureFn pressure_of(const Jwl& j) {
  return [j](double rho, double e) { return state(j, rho, e).P; };
}

TEST(Hugoniot, KaptonStandardAtDensityIsTheReferenceCurve) {
  // Standard MG with zero-pressure rest state: P_H = rho0 C0^2 eta / (1 - s eta)^2;
  // Python/mpmath at eta = 0.2: 4.10941603727469526. 1e-13: as for G above.
  const MieGruneisen k = kapton(EnergyForm::standard);
  const ShockState s = hugoniot_at_density(pressure_of(k), k.rho0, 0.0, 0.0, 1.7675);
  EXPECT_LT(rel_diff(s.P, 4.10941603727469526), 1e-13);
  EXPECT_LT(rel_diff(s.e, 0.5 * s.P * (1 / k.rho0 - 1 / 1.7675)), 1e-14);
  EXPECT_LT(rel_diff(state(k, s.rho, s.e).P, s.P), 1e-13);
}

TEST(Hugoniot, KaptonStandardIsLinearUsUp) {
  // The standard form is built on Us = C0 + s up; 1e-10 leaves room for the root in rho
  // (Brent to machine precision) and the square roots in up and Us.
  const MieGruneisen k = kapton(EnergyForm::standard);
  for (double up : {0.5, 1.0, 2.0}) {
    const ShockState s = hugoniot_at_up(pressure_of(k), k.rho0, 0.0, 0.0, up);
    EXPECT_LT(rel_diff(s.up, up), 1e-12);
    EXPECT_LT(rel_diff(s.Us, k.C0 + k.s * up), 1e-10) << up;
    EXPECT_LT(rel_diff(s.P, k.rho0 * s.Us * up), 1e-12);  // momentum jump
  }
}

TEST(Hugoniot, KaptonLiteralIsNotLinearUsUp) {
  // K = gamma0 rho stiffens the hot Hugoniot: the literal form misses the fitted line.
  const MieGruneisen k = kapton(EnergyForm::literal);
  const ShockState s = hugoniot_at_up(pressure_of(k), k.rho0, 0.0, 0.0, 1.5);
  const double linear = k.C0 + k.s * 1.5;
  std::printf("Kapton at up = 1.5: Us literal = %.6f, linear = %.6f\n", s.Us, linear);
  EXPECT_GT(rel_diff(s.Us, linear), 0.01);
}

TEST(Hugoniot, RejectsNonShocks) {
  const MieGruneisen k = kapton(EnergyForm::standard);
  EXPECT_THROW(hugoniot_at_density(pressure_of(k), k.rho0, 0, 0, k.rho0), std::domain_error);
  EXPECT_THROW(hugoniot_at_up(pressure_of(k), k.rho0, 0, 0, 0.0), std::domain_error);
}

TEST(ImpedanceMatch, KaptonOnKaptonSplitsVelocity) {
  // Symmetric impact: the interface moves at v/2. The bracket (0, v) bisects onto v/2 at
  // the first step, where both sides evaluate the same expression: exact.
  const MieGruneisen k = kapton(EnergyForm::standard);
  const ImpactState s =
      impedance_match(pressure_of(k), k.rho0, 0.0, pressure_of(k), k.rho0, 0.0, 2.2);
  EXPECT_NEAR(s.u_interface, 1.1, 1e-15);
  EXPECT_EQ(s.flyer.P, s.target.P);
}

TEST(ImpedanceMatch, KaptonOnUnreactedHns) {
  const MieGruneisen k = kapton(EnergyForm::standard);
  const Jwl u = hns4_unreacted(EnergyForm::standard);
  // Python/mpmath impedance match (closed-form Hugoniots of both materials):
  //   e0 = 0:           u = 1.07338311303258, P = 6.8907259106383 GPa
  //   e0 = e(P=0):      u = 1.06814915754579, P = 6.9345493774027 GPa
  // 1e-9: the root in u is to machine precision; the reference digits are 15.
  struct Case {
    double e0, u, P;
  };
  for (const Case c : {Case{0.0, 1.07338311303258, 6.8907259106383},
                       Case{energy_at_pressure(u, u.rho0, 0.0), 1.06814915754579,
                            6.9345493774027}}) {
    const ImpactState s = impedance_match(pressure_of(k), k.rho0, 0.0, pressure_of(u), u.rho0,
                                          c.e0, 2.2);
    std::printf(
        "Kapton -> HNS-IV (standard, e0_HNS = %.6f) at 2.2 km/s: P = %.6f GPa, u = %.6f "
        "mm/us\n  Kapton: rho = %.6f, up = %.6f, Us = %.6f;  HNS: rho = %.6f, up = %.6f, "
        "Us = %.6f\n",
        c.e0, s.target.P, s.u_interface, s.flyer.rho, s.flyer.up, s.flyer.Us, s.target.rho,
        s.target.up, s.target.Us);
    EXPECT_LT(rel_diff(s.flyer.P, s.target.P), 1e-9);
    EXPECT_LT(rel_diff(s.u_interface, c.u), 1e-9);
    EXPECT_LT(rel_diff(s.target.P, c.P), 1e-9);
    EXPECT_LT(rel_diff(s.flyer.up + s.target.up, 2.2), 1e-12);
    EXPECT_LT(rel_diff(s.flyer.Us, k.C0 + k.s * s.flyer.up), 1e-10);
  }
}

TEST(ImpedanceMatch, ThrowsWithoutBracket) {
  // A flyer pre-loaded to 10 GPa at rest cannot be matched by a slow impact.
  const MieGruneisen k = kapton(EnergyForm::standard);
  const double e_hot = energy_at_pressure(k, k.rho0, 10.0);
  EXPECT_THROW(impedance_match(pressure_of(k), k.rho0, e_hot, pressure_of(k), k.rho0, 0.0, 0.01),
               std::runtime_error);
}

}  // namespace
