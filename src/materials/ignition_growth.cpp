// Ignition and Growth rate and its per-particle integration; see ignition_growth.hpp.
//
// At fixed rho and e, dF/dt = R(F) = burn_rate(mu, P(rho, e, F), F) is an autonomous
// scalar ODE. Each (sub-)step is the predictor-corrector of section 4.1 (explicit
// midpoint: rate at the old F, half step, P there from the mixture EOS, corrected rate,
// full step), second order where R is smooth. R has three non-smooth places:
//  - F = F0max, where the ignition term (hundreds per us on the shock) switches off. A step
//    over it evaluates its corrected rate on the wrong side, so F overshoots or undershoots
//    F0max by O(dF per step): the amount burnt in the ignition phase, which the report
//    calibrates (section 5.2), would then depend on dt and N_sub,max. The step that would
//    cross it is shortened to land on F0max (landing_step).
//  - F = 1, where (1 - F)^c with c < 1 brings R to zero in finite time: a step that would
//    pass 1 ends exactly at 1. This is the end of the reaction, not a clamp of the input.
//  - F = 0, where F^d (d < 1) has an infinite slope; ignition seeds the growth terms.
#include "src/materials/ignition_growth.hpp"

#include <algorithm>
#include <cmath>

namespace ignis::materials {

IgnitionGrowth hns4_ignition_growth(double F0max) {
  IgnitionGrowth ig;
  ig.I = 1.4e6;
  ig.b = 0.667;
  ig.a = 0.2669;
  ig.X = 4.0;
  ig.F0max = F0max;
  ig.G1 = 0.37;
  ig.c = 0.667;
  ig.d = 0.667;
  ig.y = 2.0;
  ig.F1max = 1.0;
  ig.G2 = 0.0148;
  ig.e = 0.667;
  ig.g = 0.667;
  ig.z = 3.0;
  ig.F2min = 0.0;
  return ig;
}

namespace {

bool ignition_active(const IgnitionGrowth& ig, double mu, double F) {
  return mu > 1.0 + ig.a && F >= 0.0 && F < ig.F0max;
}

}  // namespace

namespace {

// x^p with Table 2.2's whole exponents (X = 4, y = 2, z = 3) by multiplication: the burn
// runs per particle per sub-step, and pow() was most of its cost.
double power(double x, double p) {
  if (p == 2.0) return x * x;
  if (p == 3.0) return x * x * x;
  if (p == 4.0) {
    const double x2 = x * x;
    return x2 * x2;
  }
  return std::pow(x, p);
}

// x^p, reusing x^q = xq when the exponents agree (b = c = e and d = g in Table 2.2).
double power_reusing(double x, double p, double q, double xq) {
  return p == q ? xq : power(x, p);
}

}  // namespace

RateTerms burn_rate_terms(const IgnitionGrowth& ig, double mu, double P, double F) {
  RateTerms t;
  const double unburnt = 1.0 - F;
  if (ignition_active(ig, mu, F))
    t.ignition = ig.I * power(unburnt, ig.b) * power(mu - 1.0 - ig.a, ig.X);
  const bool grow1 = P > 0.0 && F > 0.0 && F < ig.F1max;
  const bool grow2 = P > 0.0 && F > ig.F2min && F < 1.0;
  if (!grow1 && !grow2) return t;
  // (1-F)^c F^d: with c = d (Table 2.2: all 0.667) one power of F (1 - F) serves both
  // growth terms.
  double w1 = 0, w2 = 0;
  if (ig.c == ig.d && ig.e == ig.g && ig.c == ig.e) {
    w1 = w2 = power(F * unburnt, ig.c);
  } else {
    const double F_d = power(F, ig.d);
    w1 = power_reusing(unburnt, ig.c, ig.b, power(unburnt, ig.b)) * F_d;
    w2 = power(unburnt, ig.e) * power_reusing(F, ig.g, ig.d, F_d);
  }
  if (grow1) t.growth1 = ig.G1 * w1 * power(P, ig.y);
  if (grow2) t.growth2 = ig.G2 * w2 * power(P, ig.z);
  return t;
}

double burn_rate(const IgnitionGrowth& ig, double mu, double P, double F) {
  return burn_rate_terms(ig, mu, P, F).total();
}

namespace {

// One particle over one hydro step: rho, e and hence mu are fixed.
struct Particle {
  const IgnitionGrowth& ig;
  MixtureTerms eos;  // the components at this rho, evaluated once
  double rho, e, mu;
  double pressure(double F) const { return mixture_pressure(eos, e, F); }
  double rate(double F) const { return burn_rate(ig, mu, pressure(F), F); }
};

struct SubStep {
  double F;     // burn fraction at the end
  double used;  // time the sub-step took
};

// Section 4.1 over h from F0, with r0 = R(F0). If the predictor's half step already reaches
// 1, the reaction ends within the step: near F = 1, R ~ (1 - F)^(2/3) and the unburnt
// remainder u0 <= r0 h/2 burns out in a time ~ 3 u0/r0, so ending at 1 is an O(h^3) local
// error, and evaluating R beyond 1 (where (1 - F)^c is undefined) is avoided.
SubStep predictor_corrector(const Particle& p, double F0, double r0, double h) {
  const double F_half = F0 + 0.5 * h * r0;
  if (F_half >= 1.0) return {1.0, h};
  const double F1 = F0 + h * p.rate(F_half);
  return {std::min(F1, 1.0), h};  // a step that would pass 1 ends at 1: the reaction is over
}

// A predictor-corrector step from F0 < F0max with the ignition term on. Its predictor is
// limited to the part of the step below F0max, so the corrected rate rh is evaluated where
// ignition is still on (evaluating it past F0max is how the plain step loses the ignition
// term early). If the step with its own rate reaches F0max within h (linear: F0 + t rh), it
// stops there, exactly on F0max, after (F0max - F0)/rh; the rest of the hydro step continues
// with the ignition term off. The landing time is second-order accurate, and it happens
// once per particle, so the integrator keeps its order and the ignition phase burns F0max
// whatever dt and N_sub,max are.
SubStep landing_step(const Particle& p, double F0, double r0, double h) {
  const double gap = p.ig.F0max - F0;
  const double h_eval = std::min(h, gap / r0);
  const double rh = p.rate(F0 + 0.5 * h_eval * r0);
  if (rh > 0.0 && rh * h >= gap) return {p.ig.F0max, gap / rh};
  // The corrected rate is slower than the predictor's and stops short of F0max within h:
  // an ordinary step (its midpoint a little early, an O(h^2) local error near F0max only).
  return {F0 + h * rh, h};
}

// Eqs. 4.1-4.3: 1/(N r0) clamped to [dt/N, remaining]. Eq. 4.3 lists the lower bound first,
// but the two overlap once the remaining time is shorter than dt/N (after a landing, or
// after sub-steps that are not multiples of dt/N): the remaining time must win, or the
// burn would run past the hydro step. A sliver left by round-off is taken in this sub-step.
double substep_length(double r0, double dt, int n_sub_max, double remaining) {
  double h = std::max(1.0 / (n_sub_max * r0), dt / n_sub_max);
  h = std::min(h, remaining);
  if (remaining - h <= 1e-12 * dt) h = remaining;
  return h;
}

}  // namespace

// The rate at the sub-step start sets its length (Eq. 4.2): the corrected rate depends on
// the length, so it cannot. With N_sub,max = 1 the length is always the whole step (or what
// is left after a landing), which is the reference algorithm of section 4.1.
BurnStep integrate_burn(const IgnitionGrowth& ig, const HnsEos& h, double rho, double e, double F,
                        double dt, int n_sub_max, F0maxCrossing crossing) {
  const Particle p{ig, mixture_terms(h, rho), rho, e, rho / h.unreacted.rho0};
  const int n_max = std::max(n_sub_max, 1);
  double P = p.pressure(F);
  double remaining = dt;
  int n = 0;
  while (remaining > 0.0 && F < 1.0) {
    const double r0 = burn_rate(ig, p.mu, P, F);
    if (!(r0 > 0.0)) break;  // R depends on F only: nothing will react in this step
    const double len = substep_length(r0, dt, n_max, remaining);
    const bool land = crossing == F0maxCrossing::land && ignition_active(ig, p.mu, F);
    const SubStep s = land ? landing_step(p, F, r0, len) : predictor_corrector(p, F, r0, len);
    F = s.F;
    P = p.pressure(F);
    remaining -= s.used;
    ++n;
  }
  return {F, P, n};
}

}  // namespace ignis::materials
