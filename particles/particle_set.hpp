// Particle storage: structure of arrays, real particles first, ghost copies appended.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "particles/fields.hpp"

namespace ignis::sph {

// The state that is integrated in time, and what the EOS derives from it (P, c). Every
// array is declared in fields() (fields.hpp): add a field there and it is resized, imaged
// into ghosts, permuted, remapped and written with the others.
// ParticleSet::held of an outflow buffer's particle (an inflow buffer's is 1).
inline constexpr std::uint8_t kOutflowHeld = 2;

template <int D>
struct ParticleSet {
  // integrated state
  std::vector<Vec<D>> x, v;
  std::vector<double> rho, e, alpha, lambda;
  // div v at the last evaluation (the Cullen-Dehnen switch's time derivative of it)
  std::vector<double> div_v;
  // deviatoric stress and equivalent plastic strain; empty when no material has strength
  std::vector<Tensor<D>> S;
  std::vector<double> eps_p;
  // B - I, B = F F^T the left Cauchy-Green tensor of the particle's neighbourhood since it
  // was placed (F its deformation gradient): the stretch whose largest principal value sets
  // h under the spacing rule (sph_params.hpp). Zero for a fresh particle, and for the
  // particles a regularisation places on a new lattice; empty unless that rule is on.
  std::vector<Tensor<D>> stretch;
  // fixed per particle
  std::vector<double> m, h;
  std::vector<std::int32_t> material;
  // derived by the materials at the current state
  std::vector<double> P, c;
  // burn fraction of reactive materials; empty when the scene has no reaction
  std::vector<double> F;
  // 1 where the material has failed in tension (it then carries neither tension nor shear);
  // empty when no material has a tensile limit
  std::vector<std::uint8_t> failed;
  // Non-zero where the particle lies in an open boundary's buffer (src/driver/moving_domain.hpp):
  // it is evaluated (a neighbour of the others, its rates booked as what crosses the
  // boundary) but not integrated: it keeps its state and drifts at its velocity, which an
  // outflow buffer's (kOutflowHeld; an inflow buffer's is 1, at rest) takes from the flow
  // ahead of it. Empty without open boundaries.
  std::vector<std::uint8_t> held;
  // A particle's label, unique over the run and independent of its index: it follows the
  // particle through every reordering, and a created particle takes the next one.
  std::vector<std::uint64_t> id;
  // Where the particle's material was at t = 0 (a Lagrangian coordinate: run distances
  // and gauges are measured in it).
  std::vector<Vec<D>> x0;
  // The state of the last evaluation (fields.hpp); empty where nothing reorders (1D).
  std::vector<EvaluatedState<D>> evaluated;

  static constexpr auto fields() {
    using P = ParticleSet;
    using G = GhostRule;
    using T = Transfer;
    return std::make_tuple(
        field("position", &P::x, G::position, T::placed),
        field("velocity", &P::v, G::vector, T::intensive),
        field("density", &P::rho, G::copy, T::intensive),
        field("energy", &P::e, G::copy, T::intensive),
        field("alpha", &P::alpha, G::copy, T::intensive),
        field("lambda", &P::lambda, G::copy, T::intensive),
        field("velocity_divergence", &P::div_v, G::copy, T::intensive),
        field(nullptr, &P::S, G::tensor, T::intensive, true),  // written as its von Mises norm
        field("plastic_strain", &P::eps_p, G::copy, T::intensive, true),
        field(nullptr, &P::stretch, G::tensor, T::placed, true),  // a new lattice: zero
        field("mass", &P::m, G::copy, T::extensive),
        field("smoothing_length", &P::h, G::copy, T::placed),
        field("material", &P::material, G::copy, T::label),
        field("pressure", &P::P, G::copy, T::derived),
        field("sound_speed", &P::c, G::copy, T::derived),
        field("burn_fraction", &P::F, G::copy, T::intensive, true),
        field("failed", &P::failed, G::copy, T::label, true),
        field("held", &P::held, G::copy, T::label, true),
        field("id", &P::id, G::copy, T::identity),
        field("initial_position", &P::x0, G::position, T::lagrangian),
        field(nullptr, &P::evaluated, G::copy, T::derived, true));
  }

  // Ghosts are appended after the first n_real particles: ghost g = n_real + k copies
  // particle origin[k] through image[k]. In a distributed run the first n_halo ghosts are
  // copies of other ranks' particles (particles/halo.hpp), each its own origin; the images
  // after them are made of the real and the halo particles (the sources).
  std::size_t n_real = 0, n_halo = 0;
  std::vector<std::uint32_t> origin;
  std::vector<GhostImage<D>> image;
  // The id the next created particle takes.
  std::uint64_t next_id = 0;

  std::size_t size() const { return x.size(); }
  std::size_t n_ghost() const { return x.size() - n_real; }
  std::size_t n_sources() const { return n_real + n_halo; }
  bool has_strength() const { return !S.empty(); }
  bool is_held(std::size_t a) const { return !held.empty() && held[a] != 0; }

  bool has_stretch() const { return !stretch.empty(); }
  void enable_stretch() { stretch.assign(size(), Tensor<D>::Zero()); }

  void enable_strength() {
    S.assign(size(), Tensor<D>::Zero());
    eps_p.assign(size(), 0.0);
  }

  // Grows or shrinks the set to n particles; particles created here are new (zero state,
  // fresh ids). Optional fields stay empty where they are.
  void resize(std::size_t n) {
    const std::size_t old = size();
    resize_storage(n);
    for (std::size_t a = old; a < n; ++a) id[a] = next_id++;
  }

  // Every field's array to n entries, new entries zero; ids are not assigned (ghost slots
  // take their origin's).
  void resize_storage(std::size_t n) {
    for_each_field(*this, [n](const auto& f, auto& a) {
      using T = typename std::remove_reference_t<decltype(a)>::value_type;
      if (!f.optional || !a.empty()) a.resize(n, zero_value<T>());
    });
  }

  // Sets the initial positions to the current ones (the scene calls it once it is built).
  void record_initial_positions() { x0 = x; }

  // Drops the ghosts: the real particles alone remain.
  void drop_ghosts() {
    resize_storage(n_real);
    origin.clear();
    image.clear();
    n_halo = 0;
  }
  // Drops the images, keeping the halo.
  void drop_images() {
    resize_storage(n_sources());
    origin.resize(n_halo);
    image.resize(n_halo);
  }

  // Refreshes ghost k (an index >= n_real) from its origin, as after a change of the real state.
  void copy_ghost(std::size_t k, std::uint32_t o, const GhostImage<D>& g) {
    for_each_field(*this, [&](const auto& f, auto& a) {
      if (!a.empty()) a[k] = imaged<D>(a[o], f.ghost, g);
    });
  }

  // Reorders the real particles (ghosts must have been dropped): new particle i is old
  // particle perm[i].
  void permute(const std::vector<std::uint32_t>& perm) {
    for_each_field(*this, [&perm](const auto&, auto& a) {
      if (a.empty()) return;
      auto old = a;
      for (std::size_t i = 0; i < perm.size(); ++i) a[i] = old[perm[i]];
    });
  }
};

// The particles `keep` of p (real or ghost entries), in that order, as real particles: a
// gather of each field, so that a small subset of a large set costs only its own size.
template <int D>
ParticleSet<D> subset(const ParticleSet<D>& p, const std::vector<std::uint32_t>& keep) {
  ParticleSet<D> q;
  for_each_field(q, [&](const auto& f, auto& to) {
    using T = typename std::remove_reference_t<decltype(to)>::value_type;
    const auto& from = p.*(f.member);
    if (from.empty()) {
      if (!f.optional) to.assign(keep.size(), zero_value<T>());
      return;
    }
    to.resize(keep.size());
    for (std::size_t i = 0; i < keep.size(); ++i) to[i] = from[keep[i]];
  });
  q.n_real = keep.size();
  q.next_id = p.next_id;
  return q;
}

// Appends b's real particles to a's (same optional fields).
template <int D>
void append(ParticleSet<D>& a, const ParticleSet<D>& b) {
  for_each_field(a, [&b](const auto& f, auto& to) {
    const auto& from = b.*(f.member);
    to.insert(to.end(), from.begin(), from.end());
  });
  a.n_real = a.size();
  a.next_id = std::max(a.next_id, b.next_id);
}

// Time derivatives of the integrated state, and the per-particle sums the switches use; for
// the real particles only. Pair quantities are per entry k of the neighbour list.
template <int D>
struct Rates {
  std::vector<Vec<D>> dv, dx;          // acceleration; XSPH-corrected velocity (Eq. 2.23)
  std::vector<double> dlnrho, de;      // Eq. 2.24 over rho; Eq. 2.26 (work and conduction)
  std::vector<double> de_conduction;   // the conduction part of de alone
  std::vector<double> lap_e, v_sig;    // Eq. 2.7 of thermal e (same material); Eq. 2.32
  std::vector<double> closest;         // the distance to the nearest neighbour
  std::vector<Tensor<D>> dS;           // Eq. 2.13 (strength only)
  // Per neighbour entry k of particle a: the pair vector whose work heats a,
  // de_a = -1/2 m_b g[k] . u_ab (pair_terms.hpp, work_rate). Under the equal split it is
  // the force itself (the acceleration of a from b is m_b g_ab); under the own split,
  // g_ab + (g_a - g_b), a's share doubled. Kept so that the step can book the work with
  // time-centred velocities.
  std::vector<Vec<D>> g;
  // Per-particle factors of the pair terms, for real and ghost particles alike.
  std::vector<double> P_over_rho2, volume;
  std::vector<double> inv_moment;  // 1 / the lattice moment (SphParams::moment_correction)
  // 1 / each side's half moment, toward smaller and larger x (SphParams::moment_by_side),
  // for real and ghost particles.
  std::vector<double> inv_moment_side[2];
  std::vector<double> spacing;  // the contact core's s_a (rates.hpp)
  std::vector<double> e_thermal;  // the energy conduction acts on (rates.hpp)
  std::vector<Tensor<D>> S_over_rho2, R_tensile;  // strength; Monaghan's R (2000)
  // The velocity reconstruction (dissipation.hpp): dv_k/dx_l and the local spacing
  // (m / rho)^(1/D), for real and ghost particles.
  std::vector<Tensor<D>> grad_v;
  std::vector<double> local_spacing;

  void resize(std::size_t n_real, std::size_t n_all, std::size_t entries, bool strength) {
    dv.assign(n_real, Vec<D>::Zero());
    dx.assign(n_real, Vec<D>::Zero());
    for (auto* a : {&dlnrho, &de, &de_conduction, &lap_e, &v_sig, &closest}) a->assign(n_real, 0.0);
    P_over_rho2.resize(n_all);
    volume.resize(n_all);
    e_thermal.resize(n_all);
    g.resize(entries);
    if (strength) {
      dS.assign(n_real, Tensor<D>::Zero());
      S_over_rho2.resize(n_all);
    } else {
      dS.clear();
      S_over_rho2.clear();
    }
  }
};

}  // namespace ignis::sph
