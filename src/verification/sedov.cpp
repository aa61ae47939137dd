// Sedov-Taylor blast; see sedov.hpp. Kamm & Timmes write the standard-case profile in
// closed form as functions of the similarity velocity V in [V0, V2] (V0 at the centre, V2
// behind the shock), through x1..x4 and the exponents alpha0..alpha5 (their Eqs. for
// omega = 0, kept here under their names a0..a5).
//
// The parametrisation here differs from theirs in one respect, for robustness: with
// delta = V - V0, lambda = r/R behaves like delta^(-a2) at the centre, and -a2 =
// (gamma-1)/(2(gamma-1)+j) is small for gamma near 1, so delta underflows long before
// lambda is small (delta ~ 1e-300 at lambda = 0.1 for gamma = 1.01). Everything is
// therefore evaluated in logarithms of t = ln(delta/(V2-V0)) / p with p = -1/a2, which
// makes ln(lambda) ~ t + const near the centre and t = 0 at the shock. The profile and
// the energy integral are then smooth in t, and no intermediate quantity under- or
// overflows.
#include "src/verification/sedov.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ignis::verification {

namespace {

struct Coefficients {
  int j;
  double gamma;
  double a, b, c, d, e;           // Kamm & Timmes' a_val .. e_val
  double a0, a1, a2, a3, a4, a5;  // the exponents alpha0 .. alpha5
  double V0, V2, L;               // V at the centre, behind the shock, L = V2 - V0
  double p;                       // delta = L exp(p t)
  double ln_x2_shock;             // ln x2 at t = 0, i.e. ln(b c L)
};

void check(const SedovProblem& sp) {
  const int j = sp.geometry;
  if (j < 1 || j > 3) throw std::invalid_argument("Sedov problem: geometry must be 1, 2 or 3");
  const double g = sp.gamma;
  if (!(g > 1.0) || !std::isfinite(g))
    throw std::invalid_argument("Sedov problem: gamma must exceed 1");
  // The standard case is V2 < V* = 2/(j(gamma-1)+2), i.e. gamma (j-2) < 3j-2.
  if (!(g * (j - 2) < 3.0 * j - 2.0))
    throw std::invalid_argument(
        "Sedov problem: gamma >= 7 (spherical) is the singular or vacuum case");
  if (std::abs(g - 2.0) < 1e-6)
    throw std::invalid_argument("Sedov problem: gamma = 2 is a 0/0 of the closed form (omega3)");
  if (!(sp.rho0 > 0.0) || !std::isfinite(sp.rho0) || !(sp.E > 0.0) || !std::isfinite(sp.E))
    throw std::invalid_argument("Sedov problem: rho0 and E must be positive and finite");
}

Coefficients coefficients(int j, double g) {
  Coefficients k{};
  k.j = j;
  k.gamma = g;
  const double n = j + 2.0;  // j + 2 - omega with omega = 0
  k.a = n * (g + 1.0) / 4.0;
  k.b = (g + 1.0) / (g - 1.0);
  k.c = n * g / 2.0;
  k.d = n * (g + 1.0) / (n * (g + 1.0) - 2.0 * (2.0 + j * (g - 1.0)));
  k.e = (2.0 + j * (g - 1.0)) / 2.0;
  k.a0 = 2.0 / n;
  k.a2 = -(g - 1.0) / (2.0 * (g - 1.0) + j);
  k.a1 = n * g / (2.0 + j * (g - 1.0)) * (2.0 * j * (2.0 - g) / (g * n * n) - k.a2);
  k.a3 = j / (2.0 * (g - 1.0) + j);
  k.a4 = n * j * k.a1 / (j * (2.0 - g));
  k.a5 = -2.0 * j / (j * (2.0 - g));
  k.V0 = 2.0 / (n * g);
  k.V2 = 4.0 / (n * (g + 1.0));
  k.L = k.V2 - k.V0;
  k.p = -1.0 / k.a2;
  k.ln_x2_shock = std::log(k.b * k.c * k.L);
  return k;
}

// The profile at parameter t <= 0: lambda = r/R and the ratios to the post-shock values
// f = u/u2, g = rho/rho2, h = P/P2 (Kamm & Timmes' lambda, f, g, h), plus d ln(lambda)/dt.
struct Profile {
  double ln_lambda, dln_lambda_dt, f, g, h;
};

Profile profile(const Coefficients& k, double t) {
  const double delta = k.L * std::exp(k.p * t);  // underflows to 0 harmlessly at the centre
  const double V = k.V0 + delta;
  const double ln_x1 = std::log(k.a * V);
  const double ln_x2 = k.ln_x2_shock + k.p * t;  // x2 = b (c V - 1) = b c delta
  const double x3 = k.d * (1.0 - k.e * V);
  const double ln_x3 = std::log(x3);
  const double ln_x4 = std::log(k.b * (1.0 - k.c * V / k.gamma));

  Profile out;
  out.ln_lambda = -k.a0 * ln_x1 - k.a2 * ln_x2 - k.a1 * ln_x3;
  // d ln(lambda)/dV times d delta/dt = p delta; the x2 term contributes -a2 p = 1.
  out.dln_lambda_dt = 1.0 + k.p * delta * (k.a1 * k.d * k.e / x3 - k.a0 / V);
  out.f = std::exp(ln_x1 + out.ln_lambda);
  out.g = std::exp(k.a3 * ln_x2 + k.a4 * ln_x3 + k.a5 * ln_x4);
  out.h = std::exp(k.a0 * k.j * ln_x1 + (k.a4 - 2.0 * k.a1) * ln_x3 + (1.0 + k.a5) * ln_x4);
  return out;
}

// h at the centre (t -> -infinity): the central pressure is finite although rho -> 0.
double centre_h(const Coefficients& k) {
  return std::exp(k.a0 * k.j * std::log(k.a * k.V0) +
                  (k.a4 - 2.0 * k.a1) * std::log(k.d * (1.0 - k.e * k.V0)) +
                  (1.0 + k.a5) * std::log(k.b * (1.0 - k.c * k.V0 / k.gamma)));
}

// Integral over lambda in (0, 1) of (g f^2 + h) lambda^(j-1), the energy in units of the
// post-shock state, written as an integral over s = exp(t) in (0, 1) and done by tanh-sinh
// quadrature: the integrand has algebraic (non-integer power) behaviour at s = 0, which
// the double-exponential map absorbs. The error roughly squares with each halving of the
// step, so successive levels agreeing to 1e-12 leaves the integral at round-off; 1e-12,
// not tighter, because near gamma = 2 the closed form's cancelling exponents add ~1e-13
// of noise. Typically 100 to 500 points.
double energy_integral(const Coefficients& k) {
  const double pi = std::numbers::pi;
  // With s = (1 + tanh u)/2, u = (pi/2) sinh(tau): ds/s = pi cosh(tau) (1 - s) dtau, and
  // t = ln s = -log1p(exp(-2u)), 1 - s = 1/(1 + exp(2u)), both free of cancellation.
  const auto term = [&](double tau) {
    const double u = 0.5 * pi * std::sinh(tau);
    if (u > 350.0) return 0.0;  // weight below 1e-300: the shock end
    const double t = -std::log1p(std::exp(-2.0 * u));
    const Profile pr = profile(k, t);
    const double lambda_j = std::exp(k.j * pr.ln_lambda);
    return pi * std::cosh(tau) / (1.0 + std::exp(2.0 * u)) * (pr.g * pr.f * pr.f + pr.h) *
           lambda_j * pr.dln_lambda_dt;
  };
  // |tau| <= 4 reaches s ~ 1e-37 and 1 - s ~ 1e-37; beyond, the terms are below round-off.
  constexpr double tau_max = 4.0;
  double h = 0.5;
  double sum = term(0.0);
  for (int i = 1; i * h <= tau_max; ++i) sum += term(i * h) + term(-i * h);
  double integral = h * sum;
  for (int level = 1; level <= 10; ++level) {
    h *= 0.5;  // the new abscissas are the odd multiples of the halved step
    for (int i = 1; i * h <= tau_max; i += 2) sum += term(i * h) + term(-i * h);
    const double next = h * sum;
    const bool converged = level >= 3 && std::abs(next - integral) <= 1e-12 * std::abs(next);
    integral = next;
    if (converged) return integral;
  }
  throw std::runtime_error("Sedov problem: the energy integral did not converge");
}

double alpha_of(const Coefficients& k) {
  // E = A_j rho0 R^j Rdot^2 * 2/(gamma^2-1) * integral, Rdot = 2R/((j+2)t), with the
  // measure A_j of r^(j-1) dr: 1 (one side of the plane), 2 pi, 4 pi.
  const double pi = std::numbers::pi;
  const double measure = k.j == 1 ? 1.0 : (k.j == 2 ? 2.0 * pi : 4.0 * pi);
  const double n = k.j + 2.0;
  return measure * 8.0 / (n * n * (k.gamma * k.gamma - 1.0)) * energy_integral(k);
}

// t <= 0 with ln(lambda(t)) = ln_lambda < 0. ln(lambda) is increasing in t with slope
// -> 1 at the centre, so a Newton step from the centre asymptote is nearly exact there;
// the bracket keeps it safe elsewhere.
double parameter_at(const Coefficients& k, double ln_lambda) {
  // ln(lambda) - t -> this constant as t -> -infinity.
  const double asymptote = -k.a0 * std::log(k.a * k.V0) - k.a2 * k.ln_x2_shock -
                           k.a1 * std::log(k.d * (1.0 - k.e * k.V0));
  double hi = 0.0;  // residual -ln_lambda > 0 here
  double lo = std::min(ln_lambda - asymptote, 0.0) - 1.0;
  for (int i = 0; profile(k, lo).ln_lambda >= ln_lambda; ++i) {
    if (i == 200) throw std::runtime_error("Sedov problem: no bracket for r/R");
    hi = lo;
    lo -= 2.0 * (1.0 + std::abs(lo));
  }
  double t = std::min(std::max(ln_lambda - asymptote, lo), hi);
  for (int it = 0; it < 200; ++it) {
    const Profile pr = profile(k, t);
    const double res = pr.ln_lambda - ln_lambda;
    if (res == 0.0) return t;
    (res < 0.0 ? lo : hi) = t;
    double next = t - res / pr.dln_lambda_dt;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // bisect when Newton leaves
    if (std::abs(next - t) <= 1e-15 * (1.0 + std::abs(t)) || hi - lo <= 1e-15 * (1.0 + std::abs(t)))
      return next;
    t = next;
  }
  throw std::runtime_error("Sedov problem: no convergence for r/R");
}

// The energy integral costs hundreds of profile evaluations, a profile point ~10: keep the last
// alpha so that sampling a profile point by point (e.g. one call per particle) stays cheap.
double cached_alpha(const Coefficients& k) {
  thread_local int last_j = 0;
  thread_local double last_gamma = 0.0, last_alpha = 0.0;
  if (k.j != last_j || k.gamma != last_gamma) {
    last_alpha = alpha_of(k);
    last_j = k.j;
    last_gamma = k.gamma;
  }
  return last_alpha;
}

double radius(const SedovProblem& sp, const Coefficients& k, double t) {
  if (!(t > 0.0) || !std::isfinite(t))
    throw std::invalid_argument("Sedov problem: t must be positive");
  return std::pow(sp.E * t * t / (cached_alpha(k) * sp.rho0), 1.0 / (sp.geometry + 2.0));
}

}  // namespace

double sedov_alpha(const SedovProblem& sp) {
  check(sp);
  return cached_alpha(coefficients(sp.geometry, sp.gamma));
}

double shock_radius(const SedovProblem& sp, double t) {
  check(sp);
  return radius(sp, coefficients(sp.geometry, sp.gamma), t);
}

SedovState sedov_state(const SedovProblem& sp, double r, double t) {
  check(sp);
  if (!(r >= 0.0)) throw std::invalid_argument("Sedov problem: r must be non-negative");
  const Coefficients k = coefficients(sp.geometry, sp.gamma);
  const double R = radius(sp, k, t);
  if (r > R) return {sp.rho0, 0.0, 0.0};

  const double g = sp.gamma;
  const double Rdot = 2.0 / (sp.geometry + 2.0) * R / t;
  const double rho2 = sp.rho0 * (g + 1.0) / (g - 1.0);
  const double u2 = 2.0 / (g + 1.0) * Rdot;
  const double P2 = 2.0 / (g + 1.0) * sp.rho0 * Rdot * Rdot;
  if (r == 0.0) return {0.0, 0.0, P2 * centre_h(k)};
  if (r == R) return {rho2, u2, P2};

  const Profile pr = profile(k, parameter_at(k, std::log(r) - std::log(R)));
  return {rho2 * pr.g, u2 * pr.f, P2 * pr.h};
}

}  // namespace ignis::verification
