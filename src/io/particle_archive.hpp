// The archive functions (archive.hpp) of the particle set and of the step's workspace: every
// registered field (fields.hpp), the ghosts' origins and images, and what one step hands
// the next (the rates of the last evaluation, its neighbour lists and pair forces, the
// switch rates, the region at rest and the 1D search's order). Restoring them continues a
// run bit for bit as if it had not stopped.
#pragma once
#include "particles/time_step.hpp"
#include "src/io/archive.hpp"

namespace ignis::sph {

template <int D>
void archive(io::Archive& a, GhostImage<D>& g) {
  a & g.flip & g.shift;
}

template <int D>
void archive(io::Archive& a, EvaluatedState<D>& s) {
  a & s.v & s.rho & s.e & s.h & s.alpha & s.lambda & s.F & s.S;
}

template <int D>
void archive(io::Archive& a, ParticleSet<D>& p) {
  for_each_field(p, [&a](const auto&, auto& values) { a & values; });
  a & p.n_real & p.n_halo & p.origin & p.image & p.next_id;
}

inline void archive(io::Archive& a, NeighbourList& nl) { a & nl.offset & nl.index & nl.skipped; }

template <int D>
void archive(io::Archive& a, Rates<D>& r) {
  a & r.dv & r.dx & r.dlnrho & r.de & r.de_conduction & r.lap_e & r.v_sig & r.closest & r.dS & r.g;
  a & r.P_over_rho2 & r.volume & r.spacing & r.e_thermal & r.S_over_rho2 & r.R_tensile & r.grad_v &
      r.local_spacing;
}

template <int D>
void archive(io::Archive& a, RestRegion<D>& r) {
  a & r.enabled & r.quiet & r.skip & r.skipped & r.evaluated & r.skipped_total;
}

template <int D>
void archive(io::Archive& a, HeldBack<D>& b) {
  for (auto& x : b.momentum) a & x;
  a & b.energy;
}

template <int D>
void archive(io::Archive& a, StepWorkspace<D>& w) {
  a & w.rates & w.neighbours & w.rest & w.dalpha & w.dlambda & w.search.order;
  a & w.sort_interval & w.steps_since_sort & w.since_last_evaluation & w.held_back;
  bool curve = w.curve.has_value();  // an adaptive run's forest's, so that a restart sorts alike
  a & curve;
  if (a.is_loading()) w.curve.reset();
  if (curve) {
    if (!w.curve) w.curve.emplace();
    for (int k = 0; k < D; ++k) a & w.curve->lo[k];
    a & w.curve->inv_cell & w.curve->bits;
  }
}

}  // namespace ignis::sph
