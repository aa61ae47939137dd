// Second-order time integration: kick-drift-kick leapfrog with one force evaluation per step.
//
// The rates of the step's end are evaluated at the predicted state (x_{n+1}, and v, rho, e,
// alpha, lambda, S advanced by a full step with the old rates); they close the step and open
// the next one. P and c therefore belong to that predicted state, O(dt^2) from the final one.
// The energy is closed with the work of the forces of both ends at the time-centred
// velocity, so that kinetic plus internal energy is conserved to round-off.
// The density takes Eq. 2.24 as d(ln rho)/dt: each half kick multiplies rho by
// exp(dt/2 d(ln rho)/dt), exact for a constant rate and positive for any. Torn material
// expanding at P = 0 recedes faster than any signal speed the step sees (receding pairs do
// not enter it), and rho + dt/2 drho/dt went below zero there (6.2 at 2.5 um, 0.37 us).
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "particles/ghosts.hpp"
#include "particles/halo.hpp"
#include "particles/neighbours.hpp"
#include "particles/particle_set.hpp"
#include "particles/rates.hpp"
#include "particles/rest_region.hpp"

namespace ignis::sph {

template <int D>
struct HeldBack {
  Vec<D> momentum = Vec<D>::Zero();
  double energy = 0;
};

template <int D>
struct StepWorkspace {
  // The curve the particles are sorted along: an adaptive run's forest's (its leaves' points
  // then contiguous), or unset: the particles' bounding cube's.
  std::optional<CurveFrame<D>> curve;
  NeighbourSearch<D> search;
  NeighbourList neighbours;
  Rates<D> rates;
  RestRegion<D> rest;
  std::vector<double> dalpha, dlambda;
  std::vector<Vec<D>> v_half;
  std::vector<double> rho_half, e_half, alpha_half, lambda_half;
  std::vector<Tensor<D>> S_half, stretch_half;
  // The step's start: its velocities and energies, the neighbours, ghosts and pair forces
  // that acted then.
  std::vector<Vec<D>> v_start;
  std::vector<double> e_start, conduction_start, heating;
  NeighbourList neighbours_start;
  std::vector<Vec<D>> g_start;
  std::vector<std::uint32_t> origin_start;
  std::vector<GhostImage<D>> image_start;
  // Particles are reordered along the space-filling curve every `sort_interval` steps (a
  // reorder costs an extra evaluation). 1D particles barely change their order, and the 1D
  // search keeps its own: they are sorted once.
  int sort_interval = D == 1 ? 0 : 100, steps_since_sort = 0;
  // What the rates of held particles (ParticleSet::held) would have given them, summed over
  // the steps: the momentum and energy the rest of the particles received through the open
  // boundaries' buffers, as the integrator books them (the run's ledger closes with it).
  HeldBack<D> held_back;
  // The time from the last evaluation to this one (0: the same state again, as after a
  // reorder), over which the Cullen-Dehnen switch takes the rate of change of div v.
  double since_last_evaluation = 0;
  // A distributed run's other ranks (null: serial). The step's start then keeps the masses
  // of its halo, and the time-centred velocities are seen through both halos.
  Halo<D>* halo = nullptr;
  // Set while reorder_and_evaluate evaluates at the recorded state (which holds the
  // current one meanwhile).
  bool reevaluating = false;
  std::vector<double> m_start;
  std::vector<Vec<D>> u_start;
};

// The Cullen-Dehnen alpha of every real particle (and of its ghosts) from div v now (the
// trace of the velocity gradient of this evaluation) and at the last one, dt before
// (recorded by the particle): alpha acts in this evaluation's forces already.
template <int D>
void update_cullen_dehnen(ParticleSet<D>& p, const Rates<D>& r, const DissipationParams& d,
                          double dt, Halo<D>* halo) {
  const std::size_t n = p.n_real;
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    if (p.is_held(a)) continue;  // held in its state
    const double div_v = r.grad_v[a].trace();
    p.alpha[a] = cullen_dehnen_alpha(p.alpha[a], div_v, p.div_v[a], dt, p.h[a], p.c[a],
                                     d.alpha_max, d.decay_C);
    p.div_v[a] = div_v;
  }
  refresh_halo(halo, p.alpha, n);
  refresh_halo(halo, p.div_v, n);
  for (std::size_t k = p.n_halo; k < p.n_ghost(); ++k) {
    p.alpha[n + k] = p.alpha[p.origin[k]];
    p.div_v[n + k] = p.div_v[p.origin[k]];
  }
}

// The state of this evaluation, for a reorder before the next (reorder_and_evaluate).
template <int D>
void record_evaluated(ParticleSet<D>& p) {
  if (p.evaluated.empty()) return;
  const bool burning = !p.F.empty(), strength = p.has_strength();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < p.n_real; ++a) {
    auto& s = p.evaluated[a];
    s.v = p.v[a];
    s.rho = p.rho[a];
    s.e = p.e[a];
    s.h = p.h[a];
    s.alpha = p.alpha[a];
    s.lambda = p.lambda[a];
    if (burning) s.F = p.F[a];
    if (strength) s.S = p.S[a];
  }
}

// Swaps each real particle's state with the one it had at the last evaluation.
template <int D>
void swap_evaluated(ParticleSet<D>& p) {
  const bool burning = !p.F.empty(), strength = p.has_strength();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < p.n_real; ++a) {
    EvaluatedState<D>& s = p.evaluated[a];
    std::swap(s.v, p.v[a]);
    std::swap(s.rho, p.rho[a]);
    std::swap(s.e, p.e[a]);
    std::swap(s.h, p.h[a]);
    std::swap(s.alpha, p.alpha[a]);
    std::swap(s.lambda, p.lambda[a]);
    if (burning) std::swap(s.F, p.F[a]);
    if (strength) std::swap(s.S, p.S[a]);
  }
}

// Ghosts, neighbours, the materials' P and c (`derive(p, unchanged)`, over the real
// particles, which may keep P and c of those marked unchanged; it throws on an unphysical
// state), and the rates.
template <int D, class Derive>
void evaluate(ParticleSet<D>& p, StepWorkspace<D>& w, const SphParams& prm,
              const Boundaries<D>& bc, Derive&& derive) {
  p.drop_ghosts();
  derive(p, w.rest.unchanged(p.n_real));
  if (w.halo) w.halo->fill(p);
  double h_max = 0;
  for (std::size_t a = 0; a < p.n_sources(); ++a) h_max = std::max(h_max, p.h[a]);
  make_ghosts(p, bc, 2.0 * h_max);
  w.rest.enabled = prm.skip_rest;
  find_skippable(p, 2.0 * h_max, w.rest);
  build_neighbours(p, w.search, w.neighbours, w.rest.mask());
  const bool gradients = prm.dissipation.reconstruct ||
                         prm.dissipation.mode == Switch::cullen_dehnen || p.has_stretch();
  if (gradients) {
    velocity_gradients(p, w.neighbours, w.rates, w.rest.mask(), prm.dissipation.reconstruct, w.halo);
    if (prm.dissipation.mode == Switch::cullen_dehnen && w.since_last_evaluation > 0.0)
      update_cullen_dehnen(p, w.rates, prm.dissipation, w.since_last_evaluation, w.halo);
  }
  w.since_last_evaluation = 0.0;
  compute_rates(p, w.neighbours, prm, w.rates, w.rest.mask(), gradients);
  // The Cullen-Dehnen switch keeps its own div v (the velocity gradient's trace); elsewhere
  // it is the continuity equation's, for the snapshots and the grid's shock band.
  if (prm.dissipation.mode != Switch::cullen_dehnen)
    for (std::size_t a = 0; a < p.n_real; ++a) p.div_v[a] = -w.rates.dlnrho[a];
  if (prm.dissipation.variable()) {
    switch_rates(p, w.rates, prm.dissipation, w.dalpha, w.dlambda);
  } else {
    w.dalpha.assign(p.n_real, 0.0);
    w.dlambda.assign(p.n_real, 0.0);
  }
  record_quiet(p, w.rates, w.dalpha, w.dlambda, w.rest);
  if (!w.reevaluating) record_evaluated(p);
}

// Reorders the particles along the space-filling curve and evaluates the rates anew. What
// w.rest knows of the particles at rest follows them through the sort: a caller that
// changed the particles since the last evaluation forgets it first (or keeps what holds).
template <int D, class Derive>
void sort_and_evaluate(ParticleSet<D>& p, StepWorkspace<D>& w, const SphParams& prm,
                       const Boundaries<D>& bc, Derive&& derive) {
  p.drop_ghosts();
  w.rest.follow(sort_along_curve(p, w.curve ? &*w.curve : nullptr));
  w.steps_since_sort = 0;
  evaluate(p, w, prm, bc, derive);
}

// Reorders the particles along the space-filling curve (after `reorder(p)`, which may also
// hand particles to other ranks) and evaluates the rates anew at the state of the last
// evaluation: the rates are those of before, to round-off, and P and c stay those of now.
// Without a recorded state (1D), at the current one.
// `reorder` may change the particle set (a migration): what is known at rest is forgotten,
// unless `same_particles` says it only reorders them (the periodic sort).
template <int D, class Derive, class Reorder>
void reorder_and_evaluate(ParticleSet<D>& p, StepWorkspace<D>& w, const SphParams& prm,
                          const Boundaries<D>& bc, Derive&& derive, Reorder&& reorder,
                          bool same_particles = false) {
  p.drop_ghosts();
  reorder(p);
  if (!same_particles) w.rest.forget();
  if (p.evaluated.size() != p.n_real) {
    sort_and_evaluate(p, w, prm, bc, derive);
    return;
  }
  w.rest.follow(sort_along_curve(p, w.curve ? &*w.curve : nullptr));
  w.steps_since_sort = 0;
  const std::vector<double> P(p.P.begin(), p.P.begin() + static_cast<long>(p.n_real));
  const std::vector<double> c(p.c.begin(), p.c.begin() + static_cast<long>(p.n_real));
  swap_evaluated(p);  // the recorded state is now the one held aside, and is kept so
  const double since = std::exchange(w.since_last_evaluation, 0.0);
  w.reevaluating = true;
  evaluate(p, w, prm, bc, derive);
  w.reevaluating = false;
  w.since_last_evaluation = since;
  swap_evaluated(p);
  std::copy(P.begin(), P.end(), p.P.begin());
  std::copy(c.begin(), c.end(), p.c.begin());
  if (w.halo) w.halo->refill(p);
  refresh_ghosts(p);
}

// The CFL and force limits on the step at the state of the last evaluation.
template <int D>
double stable_dt(const ParticleSet<D>& p, const Rates<D>& r, double cfl) {
  double dt = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(min : dt)
  for (std::size_t a = 0; a < p.n_real; ++a) {
    if (p.is_held(a)) continue;  // not integrated
    dt = std::min(dt, cfl * p.h[a] / r.v_sig[a]);
    const double acc = r.dv[a].norm();
    if (acc > 0.0) dt = std::min(dt, 0.25 * std::sqrt(p.h[a] / acc));
  }
  return dt;
}

// S of particle a advanced by dt at rate dS, returned to the yield surface; the plastic
// strain of the return is added to eps_p when `book` (the step's final update).
template <int D>
void update_deviator(ParticleSet<D>& p, std::size_t a, const Tensor<D>& from, const Tensor<D>& dS,
                     double dt, const SphParams& prm, bool book) {
  const StrengthParams* str = strength_of(prm, p.material[a]);
  if (!str) return;
  if (!p.failed.empty() && p.failed[a]) {  // torn material has no shear strength
    p.S[a].setZero();
    return;
  }
  p.S[a] = from + dt * dS;
  const double d_eps = radial_return<D>(p.S[a], str->flow_stress(p.eps_p[a]), str->G);
  if (book) p.eps_p[a] += d_eps;
}

// The stretch B - I (ParticleSet::stretch) after a time dt of velocity gradient L:
// B' = A B A^T with A = I + dt L, the deformation F' = A F, so that B stays positive definite.
template <int D>
Tensor<D> stretched(const Tensor<D>& stretch, const Tensor<D>& L, double dt) {
  const Tensor<D> A = Tensor<D>::Identity() + dt * L;
  return A * (Tensor<D>::Identity() + stretch) * A.transpose() - Tensor<D>::Identity();
}

// Particle a's smoothing length at its state when h follows the density (sph_params.hpp).
template <int D>
double smoothing_length_of(const ParticleSet<D>& p, const SphParams& prm, std::size_t a) {
  if (!p.has_stretch()) return smoothing_length<D>(prm, p.m[a], p.rho[a]);
  return smoothing_length<D>(prm, p.m[a], p.rho[a], spacing_factor<D>(p.stretch[a]));
}

// A held particle through the first half of a step: its state as it is (the half-step
// values the second half and the heating read), drifting at its velocity.
template <int D>
void hold(ParticleSet<D>& p, StepWorkspace<D>& w, std::size_t a, bool strength, double dt) {
  w.v_half[a] = p.v[a];
  p.x[a] += dt * p.v[a];
  w.rho_half[a] = p.rho[a];
  w.e_half[a] = p.e[a];
  w.alpha_half[a] = p.alpha[a];
  w.lambda_half[a] = p.lambda[a];
  if (strength) w.S_half[a] = p.S[a];
  if (p.has_stretch()) w.stretch_half[a] = p.stretch[a];
}

// What a half kick of rates dv would give the held particles, booked: m dv dt/2 of
// momentum and the kinetic energy of that kick at the velocity they keep. With the heating
// booked at the step's end, this is exactly what the integrator's pair forces and work gave
// the other particles through them (each pair term is antisymmetric), to round-off.
template <int D>
void book_held_kick(const ParticleSet<D>& p, const std::vector<Vec<D>>& dv, double half_dt,
                    HeldBack<D>& b) {
  // Summed apart, then added to the run's totals once (their rounding stays that of a step).
  Vec<D> momentum = Vec<D>::Zero();
  double energy = 0;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    if (!p.held[a]) continue;
    const Vec<D> kick = half_dt * dv[a];
    momentum += p.m[a] * kick;
    energy += p.m[a] * p.v[a].dot(kick);
  }
  b.momentum += momentum;
  b.energy += energy;
}

// Particles that `insert` appended after the drift, before the step's evaluation (an open
// boundary's buffer, held): their half-step state is their state, and they had no rates at
// the step's start.
template <int D>
void admit_held(ParticleSet<D>& p, StepWorkspace<D>& w, std::size_t from, bool strength) {
  const std::size_t n = p.n_real;
  w.v_half.resize(n);
  for (auto* a : {&w.rho_half, &w.e_half, &w.alpha_half, &w.lambda_half}) a->resize(n);
  if (strength) w.S_half.resize(n);
  if (p.has_stretch()) w.stretch_half.resize(n);
  w.conduction_start.resize(n, 0.0);
  for (std::size_t a = from; a < n; ++a) {
    if (!p.is_held(a)) throw std::logic_error("advance: a particle inserted before the evaluation is not held");
    hold(p, w, a, strength, 0.0);
  }
}

// One step. `insert(p)`, called after the drift with the ghosts dropped, may append held
// particles (returning whether it did): they join the step's evaluation, so that adding
// them needs no evaluation of its own.
template <int D, class Derive, class Insert>
void advance(ParticleSet<D>& p, StepWorkspace<D>& w, const SphParams& prm,
             const Boundaries<D>& bc, double dt, Derive&& derive, Insert&& insert) {
  if (w.sort_interval > 0 && ++w.steps_since_sort >= w.sort_interval)
    reorder_and_evaluate(p, w, prm, bc, derive, [](ParticleSet<D>&) {}, true);
  const std::size_t n = p.n_real;
  const double h = 0.5 * dt;
  const bool strength = p.has_strength();
  const bool integrated_switch = prm.dissipation.mode != Switch::cullen_dehnen;
  const Rates<D>& r = w.rates;
  w.v_start.assign(p.v.begin(), p.v.begin() + static_cast<long>(n));
  w.e_start.assign(p.e.begin(), p.e.begin() + static_cast<long>(n));
  w.conduction_start = r.de_conduction;
  std::swap(w.neighbours_start, w.neighbours);
  w.g_start.swap(w.rates.g);
  w.origin_start = p.origin;
  w.image_start = p.image;
  if (w.halo) w.m_start.assign(p.m.begin(), p.m.begin() + static_cast<long>(p.n_sources()));
  w.v_half.resize(n);
  for (auto* a : {&w.rho_half, &w.e_half, &w.alpha_half, &w.lambda_half}) a->resize(n);
  if (strength) w.S_half.resize(n);
  const bool stretch = p.has_stretch();
  if (stretch) w.stretch_half.resize(n);
  bool any_held = !p.held.empty();
  if (any_held) book_held_kick(p, r.dv, h, w.held_back);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    if (any_held && p.held[a]) {
      hold(p, w, a, strength, dt);
      continue;
    }
    w.v_half[a] = p.v[a] + h * r.dv[a];
    w.rho_half[a] = p.rho[a] * std::exp(h * r.dlnrho[a]);
    w.e_half[a] = p.e[a] + h * r.de[a];
    w.alpha_half[a] = p.alpha[a] + h * w.dalpha[a];
    w.lambda_half[a] = p.lambda[a] + h * w.dlambda[a];
    p.x[a] += dt * (w.v_half[a] + (r.dx[a] - p.v[a]));
    p.v[a] = w.v_half[a] + h * r.dv[a];
    p.rho[a] = w.rho_half[a] * std::exp(h * r.dlnrho[a]);
    if (stretch) {
      w.stretch_half[a] = stretched<D>(p.stretch[a], r.grad_v[a], h);
      p.stretch[a] = stretched<D>(w.stretch_half[a], r.grad_v[a], h);
    }
    if (prm.h_eta > 0) p.h[a] = smoothing_length_of(p, prm, a);
    p.e[a] = w.e_half[a] + h * r.de[a];
    p.alpha[a] = w.alpha_half[a] + h * w.dalpha[a];
    p.lambda[a] = w.lambda_half[a] + h * w.dlambda[a];
    if (strength && strength_of(prm, p.material[a])) {
      w.S_half[a] = p.S[a] + h * r.dS[a];
      update_deviator(p, a, w.S_half[a], r.dS[a], h, prm, false);
    }
  }
  w.since_last_evaluation = dt;
  p.drop_ghosts();
  if (insert(p)) {
    admit_held(p, w, n, strength);
    any_held = !p.held.empty();  // also on a rank that had no particles (no held array) before
  }
  evaluate(p, w, prm, bc, derive);
  if (any_held) book_held_kick(p, r.dv, h, w.held_back);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    if (any_held && p.held[a]) {
      w.v_half[a] = p.v[a];
      continue;
    }
    p.v[a] = w.v_half[a] + h * r.dv[a];
    p.rho[a] = w.rho_half[a] * std::exp(h * r.dlnrho[a]);
    if (stretch) p.stretch[a] = stretched<D>(w.stretch_half[a], r.grad_v[a], h);
    if (prm.h_eta > 0) p.h[a] = smoothing_length_of(p, prm, a);
    if (integrated_switch) {  // the Cullen-Dehnen switch set alpha in the evaluation
      p.alpha[a] = w.alpha_half[a] + h * w.dalpha[a];
      p.lambda[a] = w.lambda_half[a] + h * w.dlambda[a];
    }
    if (strength) update_deviator(p, a, w.S_half[a], r.dS[a], h, prm, true);
    w.v_half[a] = 0.5 * (w.v_start[a] + p.v[a]);  // now the time-centred velocity
  }
  w.heating.assign(p.n_real, 0.0);
  if (w.halo) {  // the partners of the start are the start's halo, with the start's masses
    w.u_start.assign(w.v_half.begin(), w.v_half.begin() + static_cast<long>(n));
    refresh_halo(w.halo, w.u_start, n, true);
    refresh_halo(w.halo, w.v_half, p.n_real);  // with the held particles inserted, if any
  }
  add_work_rate(w.neighbours_start, w.g_start, w.halo ? w.m_start : p.m, w.halo ? w.u_start : w.v_half,
                n, w.origin_start, w.image_start, w.heating);
  add_work_rate(w.neighbours, r.g, p.m, w.v_half, p.n_real, p.origin, p.image, w.heating);
  if (any_held) {
    double heat = 0;
    for (std::size_t a = 0; a < p.n_real; ++a)
      if (p.held[a]) heat += p.m[a] * h * (w.heating[a] + w.conduction_start[a] + r.de_conduction[a]);
    w.held_back.energy += heat;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a)
    if (!any_held || !p.held[a])
      p.e[a] = w.e_start[a] + h * (w.heating[a] + w.conduction_start[a] + r.de_conduction[a]);
  apply_boundaries(p, w.rates, bc);
  // What the kick (and a crossing of a symmetry plane) changed and is read before the next
  // evaluation's fill: the burn's smoothing weighs the neighbours' F (unchanged) by m / rho
  // and W(|x_a - x_b|, h).
  refresh_halo(w.halo, p.x, n);
  refresh_halo(w.halo, p.rho, n);
  refresh_halo(w.halo, p.h, n);
  refresh_ghosts(p);
}

template <int D, class Derive>
void advance(ParticleSet<D>& p, StepWorkspace<D>& w, const SphParams& prm,
             const Boundaries<D>& bc, double dt, Derive&& derive) {
  advance(p, w, prm, bc, dt, derive, [](ParticleSet<D>&) { return false; });
}

}  // namespace ignis::sph
