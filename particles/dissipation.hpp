// Artificial viscosity (Eqs. 2.27-2.28) and conductivity (Eqs. 2.33-2.34) as pair terms, and
// the switches that set alpha and lambda per particle: the report's (Eqs. 2.29-2.32,
// 2.35-2.36) and Cullen & Dehnen's (2010); the slope-limited velocity reconstruction inside
// the viscosity (Frontiere et al. 2017, Rosswog 2020).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace ignis::sph {

// How alpha (and lambda) are set per particle.
enum class Switch {
  fixed,          // SAD: alpha = lambda stay as set
  variable,       // VAD: the report's Eqs. 2.29 and 2.35, alpha from alpha_min up at rate A
  cullen_dehnen,  // alpha jumps at once to its local target where compression sets in
                  // (Cullen & Dehnen 2010, as Phantom uses it); lambda stays at `conduction`
};

// The members' defaults are the report's (section 2.3.1: VAD, beta = 2 alpha), for code that
// builds its parameters itself (the Sedov benchmark beside SPH-EXA, unit tests); a deck's
// defaults are ignis's own (src/deck/schema.cpp: static alpha = 1, beta = 4 alpha, issue 10).
struct DissipationParams {
  Switch mode = Switch::variable;
  bool variable() const { return mode == Switch::variable; }
  double epsilon = 0.1;        // Eq. 2.28 and Eq. 2.36
  double beta_ratio = 2.0;     // beta = beta_ratio alpha (Eq. 2.27: 2)
  // variable mode (section 2.3.1 defaults; the report's A = A_u)
  double alpha_min = 0.0, alpha_max = 1.0, A = 5.0;
  double lambda_min = 0.0, lambda_max = 2.0, A_u = 5.0;
  int kappa = 1, kappa_u = 1;  // odd integers
  double decay_C = 0.1;        // Eq. 2.31; also the decay of the Cullen-Dehnen switch
  // Cullen-Dehnen: alpha's target is alpha_max H^2 A / (H^2 A + c^2)
  // (H = 2h the kernel's support), A = max(-d(div v)/dt, 0)
  // in compression; the conduction lambda is fixed.
  double conduction = 0.0;
  // The viscosity sees the velocity jump between the two particles' reconstructions at the
  // pair's midpoint, limited by van Leer's limiter on the ratio of their gradients: it
  // vanishes in a smooth (linear) flow and is the whole jump at a shock.
  bool reconstruct = false;
  // Where receding pairs get dissipation too (expansion_viscosity). Monaghan's viscosity acts
  // on approaching pairs alone; behind a detonation that leaves the sonic point without
  // dissipation, and the discrete wave jumps across it, from the strong to the weak point of
  // its Rayleigh line, and runs overdriven (docs/physics.md, "The detonation's sonic point").
  // products: pairs both of whose particles have burnt to expansion_F, where the sonic point
  // lies and the burn no longer sets the wave's strength (measured: F > 0.999 leaves +0.9 %
  // at 5 um, 0.9 -0.12 %; from F > 0 it also slows the release that quenches a sub-critical
  // burn).
  enum class Expansion { none, products, all };
  Expansion expansion = Expansion::none;
  double expansion_F = 0.9;
};

// Pi_ab of Eq. 2.27 with beta_ab = beta_ratio alpha_ab (the report's 2); vdotr = v_ab . r_ab.
inline double viscosity(double alpha_ab, double beta_ratio, double c_ab, double inv_rho_ab,
                        double h_ab, double vdotr, double r2, double eps) {
  if (vdotr >= 0.0) return 0.0;
  const double mu = h_ab * vdotr / (r2 + eps * eps * h_ab * h_ab);
  return (beta_ratio * alpha_ab * mu - alpha_ab * c_ab) * mu * inv_rho_ab;
}

// The linear dissipation of a receding pair (v_ab . r_ab > 0): the acoustic Riemann solver's
// p* = (P_a + P_b) / 2 - rho c (v_ab . r_ab / r) / 2 read as a pair pressure, which is the
// linear part of Monaghan's (1997) signal-velocity viscosity taken with either sign, so
// Pi = -alpha c_ab (v_ab . r_ab / r) / rho_ab: negative, the pair pulls against its
// separation and the work heats both particles. Its rate, alpha c / r, is within the
// Courant limit the step already keeps (approaches keep Monaghan & Gingold's viscosity).
inline double expansion_viscosity(double alpha_ab, double c_ab, double inv_rho_ab,
                                  double vdotr, double inv_dist) {
  return -alpha_ab * c_ab * vdotr * inv_dist * inv_rho_ab;
}

// Whether a receding pair gets expansion_viscosity: everywhere (all), or where both particles
// have burnt to F_min (products; `F` empty: no reaction in the scene).
inline bool dissipates_expansion(DissipationParams::Expansion where, double F_min,
                                 const double* F, std::size_t a, std::size_t b) {
  using E = DissipationParams::Expansion;
  if (where == E::all) return true;
  return where == E::products && F && F[a] >= F_min && F[b] >= F_min;
}

// u_sig of Eq. 2.34.
inline double conduction_signal(double P_a, double P_b, double inv_rho_ab) {
  return std::sqrt(std::abs(P_a - P_b) * inv_rho_ab);
}

// Van Leer's limiter of the pair's reconstruction (Rosswog 2020, Eq. 30): A_ab = the ratio of
// the two particles' velocity gradients projected on r_ab r_ab; 1 where they agree (a smooth
// flow), falling to 0 as they differ (a shock, an extremum) and 0 where they have opposite
// signs.
inline double van_leer(double grad_a, double grad_b) {
  if (!(grad_a * grad_b > 0.0)) return 0.0;
  const double A = grad_a / grad_b;
  return std::min(1.0, 4.0 * A / ((1.0 + A) * (1.0 + A)));
}

// Particles nearer than half their spacing get the whole jump back, smoothly (Rosswog 2020's
// exp(-((eta - eta_crit) / 0.2)^2) with eta in units of the spacing): a reconstruction
// that cancels the jump of a close approach would let two particles pass through each other.
inline double close_approach_factor(double r_over_spacing) {
  constexpr double crit = 0.5, width = 0.2;
  if (r_over_spacing >= crit) return 1.0;
  const double z = (r_over_spacing - crit) / width;
  return std::exp(-z * z);
}

// alpha of the Cullen-Dehnen switch after a step of dt: the target alpha_loc of the
// compression's rise A = max(-d(div v)/dt, 0) (counted in compression only, div v < 0);
// alpha takes it at once if it is larger, else decays to it over tau = h / (decay_C c).
inline double cullen_dehnen_alpha(double alpha, double div_v, double div_v_before, double dt,
                                  double h, double c, double alpha_max, double decay_C) {
  const double rise = div_v < 0.0 && dt > 0.0 ? std::max(-(div_v - div_v_before) / dt, 0.0) : 0.0;
  // Cullen & Dehnen's h is the kernel's radius of support, 2h here.
  const double h2A = 4.0 * h * h * rise;
  const double target = alpha_max * h2A / (h2A + c * c);
  if (target >= alpha) return target;
  return target + (alpha - target) * std::exp(-dt * decay_C * c / h);
}

inline double int_pow(double x, int k) {
  double r = 1.0;
  for (int i = 0; i < k; ++i) r *= x;
  return r;
}

// d(alpha)/dt of Eq. 2.29 (or d(lambda)/dt of Eq. 2.35 with its own bounds and source).
inline double switch_rate(double value, double vmin, double vmax, double amplitude, int kappa,
                          double source, double tau) {
  return -(value - vmin) / tau + amplitude * int_pow((vmax - value) / vmax, kappa) * source;
}

// S_u of Eq. 2.36. The report's sqrt(e + eps^2 c) mixes units; read as sqrt(|e| + eps^2 c^2)
// (e goes negative in products, so its magnitude is used).
inline double conduction_source(double h, double lap_e, double e, double c, double eps) {
  return h * std::abs(lap_e) / std::sqrt(std::abs(e) + eps * eps * c * c);
}

}  // namespace ignis::sph
