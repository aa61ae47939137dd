// Ignition and Growth reaction rate of the report (section 2.5, Eqs. 2.51-2.54, Table 2.2)
// and its per-particle time integration over one hydro step (sections 4.1 and 4.2), as
// pure functions of state. Units: t in us, P in GPa, mu = rho/rho0 of the unreacted HNS.
#pragma once

#include "src/materials/eos.hpp"

namespace ignis::materials {

// The 15 parameters of Table 2.2, named as in Eqs. 2.52-2.54. `e` is the exponent of
// (1 - F) in Eq. 2.54, not an energy.
struct IgnitionGrowth {
  // Ignition, Eq. 2.52.
  double I = 0, b = 0, a = 0, X = 0, F0max = 0;
  // Growth 1, Eq. 2.53.
  double G1 = 0, c = 0, d = 0, y = 0, F1max = 0;
  // Growth 2, Eq. 2.54.
  double G2 = 0, e = 0, g = 0, z = 0, F2min = 0;
};

// Table 2.2 (Tarver & Chidester 2014). F0max = 0.08 by default; the report's section 5.2
// calibrates 0.13 for d = 25 um and 0.21 for d = 12.5 um flyers.
IgnitionGrowth hns4_ignition_growth(double F0max = 0.08);

// The three terms of Eq. 2.51, each zero outside its conditions.
struct RateTerms {
  double ignition = 0;  // dF0/dt, Eq. 2.52
  double growth1 = 0;   // dF1/dt, Eq. 2.53
  double growth2 = 0;   // dF2/dt, Eq. 2.54
  double total() const { return ignition + growth1 + growth2; }
};

// Conditions as written in the report, except that ignition includes F = 0 (the report's
// 0 < F would leave unburnt explosive unburnt for ever, since both growth terms vanish
// at F = 0):  ignition  mu > 1 + a and 0 <= F < F0max;
//             growth 1  P > 0 and 0 < F < F1max;
//             growth 2  P > 0 and F2min < F < 1.
RateTerms burn_rate_terms(const IgnitionGrowth& ig, double mu, double P, double F);
double burn_rate(const IgnitionGrowth& ig, double mu, double P, double F);

// What happens to a (sub-)step whose ignition term would carry F across F0max.
enum class F0maxCrossing {
  land,       // shorten the step to end exactly on F0max (default; see ignition_growth.cpp)
  step_over,  // the report's plain predictor-corrector: the step overshoots F0max
};

struct BurnStep {
  double F = 0;   // burn fraction at the end of the step, in [0, 1]
  double P = 0;   // mixture pressure at (rho, e, F) at the end of the step
  int n_sub = 0;  // sub-steps taken (0 when nothing reacts)
};

// Burn of one particle over a hydro step dt at fixed rho and e (e includes the chemical
// energy, so it does not change with F; burning raises P). F is expected in [0, 1].
// n_sub_max = 1: the report's reference predictor-corrector (section 4.1).
// n_sub_max > 1: the sub-stepped integrator of section 4.2 (Eqs. 4.1-4.3).
// n_sub_max < 1 is taken as 1. n_sub is at most n_sub_max + 1 (one extra where a sub-step
// lands on F0max).
// No allocation; safe to call per particle per step.
BurnStep integrate_burn(const IgnitionGrowth& ig, const HnsEos& h, double rho, double e, double F,
                        double dt, int n_sub_max, F0maxCrossing crossing = F0maxCrossing::land);

}  // namespace ignis::materials
