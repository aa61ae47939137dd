// Equations of state of the report (section 2.4, Appendix A); see eos.hpp.
//
// Sound speed. Each component is P = G_i(rho) + K_i(rho) e_i. In pressure equilibrium at
// one density with mass fractions alpha_i, e = sum alpha_i e_i = P S - sum s_i G_i with
// s_i = alpha_i / K_i and S = sum s_i, so P = (e + sum s_i G_i) / S. Differentiating
// along an isentrope at fixed F (de/drho = P/rho^2), with ds_i/drho = -s_i K_i'/K_i:
//   c^2 S = P/rho^2 + sum s_i G_i' - sum s_i (K_i'/K_i)(G_i - P).
// For one component this is c^2 = G' + e K' + K P/rho^2. For the literal form
// (K_i = omega_i mu rho, K_i'/K_i = 2/rho) it is exactly the report's Eq. A.14; Eq. 2.50
// differs from A.14 in its last term, sum dG_i/dmu, where the s_i is missing. For the
// standard form (K_i'/K_i = 1/rho) neither equation applies.
#include "src/materials/eos.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ignis::materials {

namespace {

// The two energy forms differ only in K; both return K and dK/drho.
struct KTerm {
  double K, dK_drho;
};

KTerm jwl_K(const Jwl& j, double rho) {
  const double mu = rho / j.rho0;
  if (j.form == EnergyForm::literal) return {j.omega * mu * rho, 2.0 * j.omega * mu};
  return {j.omega * rho, j.omega};
}

struct GTerm {
  double G, dG_dmu;
};

// G and dG/dmu of the low-density branch (mu < mu_L), which replaces Eq. 2.39 there.
// The power form's G(mu_L) is recomputed here rather than cached: the Jwl struct has no
// slot for it and this branch is only taken by the rare, strongly expanded particle.
GTerm low_density_G(const Jwl& j, double mu) {
  if (j.correction == LowDensityCorrection::power) {
    const double ratio = j.k == 1.0 ? j.mu_L / mu : std::pow(j.mu_L / mu, j.k);
    const double G = jwl_G(j, j.mu_L) * ratio;  // Eq. A.16
    return {G, -j.k * G / mu};                   // Eq. A.18
  }
  const double G = j.A_L * std::exp(j.R_L * mu);  // Eq. A.25
  return {G, j.R_L * G};
}

// Q of Eq. A.20 and dQ/dmu, summed over the two exponential terms and the E0 term.
struct QTerm {
  double Q, dQ_dmu;
};

QTerm q_exponential_term(double a, double r, double omega, double k, double mu) {
  const double f = std::exp(-r / mu);
  const double poly = r + (k - omega) * mu - (k + 1.0) * omega * mu * mu / r;
  const double dpoly = (k - omega) - 2.0 * (k + 1.0) * omega * mu / r;
  return {a * poly * f, a * (dpoly + poly * r / (mu * mu)) * f};
}

QTerm jwl_Q_terms(const Jwl& j, double mu) {
  const QTerm t1 = q_exponential_term(j.A, j.R1, j.omega, j.k, mu);
  const QTerm t2 = q_exponential_term(j.B, j.R2, j.omega, j.k, mu);
  const double c = (j.k + 1.0) * j.omega * j.E0;
  return {t1.Q + t2.Q + c * mu * mu, t1.dQ_dmu + t2.dQ_dmu + 2.0 * c * mu};
}

PressureSound single_state(const EosTerms& t, double rho, double e) {
  const double P = t.G + t.K * e;
  return {P, t.dG_drho + e * t.dK_drho + t.K * P / (rho * rho)};
}

}  // namespace

MieGruneisen kapton(EnergyForm form) {
  MieGruneisen m;
  m.form = form;
  return m;
}

Jwl hns4_unreacted(EnergyForm form) {
  Jwl j;
  j.rho0 = 1.6;
  j.A = 3.318e4;
  j.B = -2.5154;
  j.R1 = 11.5;
  j.R2 = 1.15;
  j.omega = 0.5675;
  j.E0 = 0.0;
  j.form = form;
  return j;
}

Jwl hns4_reacted(EnergyForm form) {
  Jwl j;
  j.rho0 = 1.6;
  j.A = 536.25;
  j.B = 27.02;
  j.R1 = 5.4;
  j.R2 = 1.8;
  j.omega = 0.45;
  j.E0 = 7.0;
  j.form = form;
  return j;
}

namespace {

// exp(-R1/mu) and exp(-R2/mu). When R1 is a whole multiple n of R2 (Table 2.1: 10 for the
// unreacted, 3 for the reacted HNS) the first is the second to the n: one exponential per
// evaluation instead of two, the EOS being most of a step's cost.
struct JwlExp {
  double e1, e2;
};

JwlExp jwl_exponentials(const Jwl& j, double mu) {
  const double e2 = std::exp(-j.R2 / mu);
  const double n = j.R1 / j.R2;
  const double whole = std::round(n);
  if (whole >= 1.0 && whole <= 16.0 && std::abs(n - whole) < 1e-12 * n) {
    double e1 = 1.0, base = e2;
    for (int k = static_cast<int>(whole); k > 0; k >>= 1, base *= base)
      if (k & 1) e1 *= base;
    return {e1, e2};
  }
  return {std::exp(-j.R1 / mu), e2};
}

double jwl_G(const Jwl& j, double mu, const JwlExp& x) {
  return j.A * (1.0 - j.omega * mu / j.R1) * x.e1 + j.B * (1.0 - j.omega * mu / j.R2) * x.e2 +
         j.omega * mu * j.E0;
}

double jwl_dG_dmu(const Jwl& j, double mu, const JwlExp& x) {
  const double w = j.omega;
  return j.A * (j.R1 / (mu * mu) - w / mu - w / j.R1) * x.e1 +
         j.B * (j.R2 / (mu * mu) - w / mu - w / j.R2) * x.e2 + w * j.E0;
}

}  // namespace

double jwl_G(const Jwl& j, double mu) { return jwl_G(j, mu, jwl_exponentials(j, mu)); }

double jwl_dG_dmu(const Jwl& j, double mu) {
  return jwl_dG_dmu(j, mu, jwl_exponentials(j, mu));
}

// Q = mu_L (mu_L G' + k G): its root is where G_L of Eq. A.16 meets G with equal slope.
double jwl_Q(const Jwl& j, double mu_L) { return jwl_Q_terms(j, mu_L).Q; }

double solve_mu_L(const Jwl& j, double mu_guess) {
  double mu = mu_guess;
  for (int it = 0; it < 100; ++it) {
    const QTerm q = jwl_Q_terms(j, mu);
    if (q.dQ_dmu == 0.0 || !std::isfinite(q.Q) || !std::isfinite(q.dQ_dmu)) break;
    const double step = q.Q / q.dQ_dmu;
    mu -= step;
    if (!(mu > 0.0)) break;
    if (std::abs(step) <= 1e-13 * mu) return mu;
  }
  throw std::runtime_error("solve_mu_L: Newton iteration on Q(mu_L) (Eq. A.20) did not converge "
                           "from mu = " + std::to_string(mu_guess));
}

Jwl with_power_correction(Jwl j, double k) {
  j.correction = LowDensityCorrection::power;
  j.k = k;
  j.mu_L = solve_mu_L(j);
  j.A_L = 0.0;
  j.R_L = 0.0;
  return j;
}

// Matching G and dG/dmu at mu_L is what A.23-A.27 amount to (A.26: R_L = F_L/G_L - 1 with
// F_L = G + G' gives R_L = G'/G); it makes c^2 continuous at mu_L for either energy form.
Jwl with_exponential_correction(Jwl j, double mu_L) {
  const double G = jwl_G(j, mu_L);
  j.correction = LowDensityCorrection::exponential;
  j.mu_L = mu_L;
  j.R_L = jwl_dG_dmu(j, mu_L) / G;
  j.A_L = G * std::exp(-j.R_L * mu_L);
  return j;
}

// P = (gamma - 1) rho e: G = 0, K = (gamma - 1) rho, so c^2 = gamma P / rho follows from the
// general P = G + K e.
EosTerms terms(const IdealGas& g, double rho) { return {0.0, 0.0, (g.gamma - 1.0) * rho, g.gamma - 1.0}; }

PressureSound state(const IdealGas& g, double rho, double e) {
  return single_state(terms(g, rho), rho, e);
}

EosTerms terms(const MieGruneisen& m, double rho) {
  const double eta = 1.0 - m.rho0 / rho;
  const double d = 1.0 - m.s * eta;
  EosTerms t;
  if (m.form == EnergyForm::literal) {
    t.K = m.gamma0 * rho;
    t.dK_drho = m.gamma0;
  } else {
    t.K = m.gamma0 * m.rho0;
    t.dK_drho = 0.0;
  }
  if (eta < 0.0 && m.linear_expansion) {
    // P = rho0 C0^2 (rho/rho0 - 1): continuous in P and dP/drho with the branch below at rho0.
    t.G = m.rho0 * m.C0 * m.C0 * (rho / m.rho0 - 1.0);
    t.dG_drho = m.C0 * m.C0;
    return t;
  }
  if (!(d > 0.0))
    throw std::domain_error("Mie-Grueneisen EOS: density " + std::to_string(rho) +
                            " g/cm^3 is at or beyond the compression limit 1 - s eta = 0");
  const double rc2 = m.rho0 * m.C0 * m.C0;
  t.G = rc2 * eta * (1.0 - 0.5 * m.gamma0 * eta) / (d * d);
  // dG/deta simplifies to rho0 C0^2 (1 + (s - gamma0) eta) / (1 - s eta)^3.
  t.dG_drho = rc2 * (1.0 + (m.s - m.gamma0) * eta) / (d * d * d) * (m.rho0 / (rho * rho));
  return t;
}

EosTerms terms(const Jwl& j, double rho) {
  const double mu = rho / j.rho0;
  GTerm g;
  if (j.correction != LowDensityCorrection::none && mu < j.mu_L) {
    g = low_density_G(j, mu);
  } else {
    const JwlExp x = jwl_exponentials(j, mu);
    g = {jwl_G(j, mu, x), jwl_dG_dmu(j, mu, x)};
  }
  const KTerm k = jwl_K(j, rho);
  return {g.G, g.dG_dmu / j.rho0, k.K, k.dK_drho};
}

PressureSound state(const MieGruneisen& m, double rho, double e) {
  return single_state(terms(m, rho), rho, e);
}

PressureSound state(const Jwl& j, double rho, double e) {
  return single_state(terms(j, rho), rho, e);
}

HnsEos hns4(EnergyForm form, LowDensityCorrection correction) {
  HnsEos h{hns4_unreacted(form), hns4_reacted(form)};
  if (correction == LowDensityCorrection::power) h.unreacted = with_power_correction(h.unreacted);
  if (correction == LowDensityCorrection::exponential)
    h.unreacted = with_exponential_correction(h.unreacted);
  return h;
}

// F is the burn fraction in [0, 1] (not checked: this runs per particle per step).
// F = 0 and F = 1 go through the single-component formula, so they cost one component's
// exponentials and equal it bit for bit; 0 < F < 1 uses the mixture rule of the header.
PressureSound mixture_state(const HnsEos& h, double rho, double e, double F) {
  if (F == 0.0) return state(h.unreacted, rho, e);
  if (F == 1.0) return state(h.reacted, rho, e);
  const EosTerms u = terms(h.unreacted, rho);
  const EosTerms r = terms(h.reacted, rho);
  const double su = (1.0 - F) / u.K;
  const double sr = F / r.K;
  const double S = su + sr;
  const double P = (e + su * u.G + sr * r.G) / S;
  const double num = su * u.dG_drho + sr * r.dG_drho - su * (u.dK_drho / u.K) * (u.G - P) -
                     sr * (r.dK_drho / r.K) * (r.G - P) + P / (rho * rho);
  return {P, num / S};
}

double mixture_pressure(const HnsEos& h, double rho, double e, double F) {
  return mixture_state(h, rho, e, F).P;
}

MixtureTerms mixture_terms(const HnsEos& h, double rho) {
  return {terms(h.unreacted, rho), terms(h.reacted, rho)};
}

// The same P as mixture_state's (bit for bit at F = 0 and 1, where one component drops out).
double mixture_pressure(const MixtureTerms& t, double e, double F) {
  if (F == 0.0) return t.unreacted.G + t.unreacted.K * e;
  if (F == 1.0) return t.reacted.G + t.reacted.K * e;
  const double su = (1.0 - F) / t.unreacted.K;
  const double sr = F / t.reacted.K;
  return (e + su * t.unreacted.G + sr * t.reacted.G) / (su + sr);
}

double energy_at_pressure(const MieGruneisen& m, double rho, double P_target) {
  const EosTerms t = terms(m, rho);
  return (P_target - t.G) / t.K;
}

double energy_at_pressure(const Jwl& j, double rho, double P_target) {
  const EosTerms t = terms(j, rho);
  return (P_target - t.G) / t.K;
}

}  // namespace ignis::materials
