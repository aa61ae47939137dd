// Second-order time integration: kick-drift-kick leapfrog with one force evaluation per step.
//
// The rates of the step's end are evaluated at the predicted state (x_{n+1}, and v, rho, e,
// alpha, lambda advanced by a full step with the old rates); they close the step and open
// the next one. P and c therefore belong to that predicted state, O(dt^2) from the final one.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

#include "particles/neighbours.hpp"
#include "particles/particle_set.hpp"
#include "particles/rates.hpp"

namespace ignis::sph {

template <int D>
struct StepWorkspace {
  PairList pairs;
  Rates<D> rates;
  std::vector<double> dalpha, dlambda;
  std::vector<Vec<D>> v_half;
  std::vector<double> rho_half, e_half, alpha_half, lambda_half;
  // The step's start: its velocities and energies, the pairs and forces that acted then.
  std::vector<Vec<D>> v_start;
  std::vector<double> e_start, conduction_start, heating;
  PairList pairs_start;
  std::vector<Vec<D>> g_start;
};

// Pairs, the materials' P and c (`derive` throws on an unphysical state), and the rates.
template <int D, class Derive>
void evaluate(ParticleSet<D>& p, StepWorkspace<D>& w, const SphParams& prm, Derive&& derive) {
  build_pairs(p, w.pairs);
  derive(p);
  compute_rates(p, w.pairs, prm, w.rates);
  if (prm.dissipation.variable) {
    switch_rates(p, w.rates, prm.dissipation, w.dalpha, w.dlambda);
  } else {
    w.dalpha.assign(p.size(), 0.0);
    w.dlambda.assign(p.size(), 0.0);
  }
}

// The CFL and force limits on the step at the state of the last evaluation.
template <int D>
double stable_dt(const ParticleSet<D>& p, const Rates<D>& r, double cfl) {
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < p.n_real; ++a) {
    dt = std::min(dt, cfl * p.h[a] / r.v_sig[a]);
    const double acc = r.dv[a].norm();
    if (acc > 0.0) dt = std::min(dt, 0.25 * std::sqrt(p.h[a] / acc));
  }
  return dt;
}

template <int D, class Derive>
void advance(ParticleSet<D>& p, StepWorkspace<D>& w, const SphParams& prm, double dt,
             Derive&& derive) {
  if constexpr (D == 1) {
    // A re-sort invalidates the stored rates' particle order: evaluate them again.
    if (sort_along_x(p)) evaluate(p, w, prm, derive);
  }
  const std::size_t n = p.n_real;
  const double h = 0.5 * dt;
  const Rates<D>& r = w.rates;
  w.v_start.assign(p.v.begin(), p.v.end());
  w.e_start.assign(p.e.begin(), p.e.end());
  w.conduction_start = r.de_conduction;
  std::swap(w.pairs_start, w.pairs);
  w.g_start.swap(w.rates.g);
  w.v_half.resize(n);
  for (auto* a : {&w.rho_half, &w.e_half, &w.alpha_half, &w.lambda_half}) a->resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    w.v_half[a] = p.v[a] + h * r.dv[a];
    w.rho_half[a] = p.rho[a] + h * r.drho[a];
    w.e_half[a] = p.e[a] + h * r.de[a];
    w.alpha_half[a] = p.alpha[a] + h * w.dalpha[a];
    w.lambda_half[a] = p.lambda[a] + h * w.dlambda[a];
    p.x[a] += dt * (w.v_half[a] + (r.dx[a] - p.v[a]));
    p.v[a] = w.v_half[a] + h * r.dv[a];
    p.rho[a] = w.rho_half[a] + h * r.drho[a];
    p.e[a] = w.e_half[a] + h * r.de[a];
    p.alpha[a] = w.alpha_half[a] + h * w.dalpha[a];
    p.lambda[a] = w.lambda_half[a] + h * w.dlambda[a];
  }
  evaluate(p, w, prm, derive);
  for (std::size_t a = 0; a < n; ++a) {
    p.v[a] = w.v_half[a] + h * r.dv[a];
    p.rho[a] = w.rho_half[a] + h * r.drho[a];
    p.alpha[a] = w.alpha_half[a] + h * w.dalpha[a];
    p.lambda[a] = w.lambda_half[a] + h * w.dlambda[a];
    w.v_half[a] = 0.5 * (w.v_start[a] + p.v[a]);  // now the time-centred velocity
  }
  w.heating.assign(p.size(), 0.0);
  add_work_rate(w.pairs_start, w.g_start, p.m, w.v_half, 1.0, w.heating);
  add_work_rate(w.pairs, r.g, p.m, w.v_half, 1.0, w.heating);
  for (std::size_t a = 0; a < n; ++a)
    p.e[a] = w.e_start[a] + h * (w.heating[a] + w.conduction_start[a] + r.de_conduction[a]);
}

}  // namespace ignis::sph
