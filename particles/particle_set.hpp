// Particle storage: structure of arrays, real particles first, ghost copies appended.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ignis::sph {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;
// The in-plane deviatoric stress; in 1D and 2D plane strain the missing diagonal terms follow
// from the zero trace (strength.hpp).
template <int D>
using Tensor = Eigen::Matrix<double, D, D>;

// How a ghost is made from its origin: x = flip * x_origin + shift (component-wise),
// v = flip * v_origin, S_kl = flip_k flip_l S_origin,kl. A mirror in the plane x_k = 0 flips
// axis k; a periodic image shifts by the period; an MPI halo copy is the identity.
template <int D>
struct GhostImage {
  Vec<D> flip = Vec<D>::Ones();
  Vec<D> shift = Vec<D>::Zero();
};

// The state that is integrated in time, and what the EOS derives from it (P, c).
template <int D>
struct ParticleSet {
  // integrated state
  std::vector<Vec<D>> x, v;
  std::vector<double> rho, e, alpha, lambda;
  // deviatoric stress and equivalent plastic strain; empty when no material has strength
  std::vector<Tensor<D>> S;
  std::vector<double> eps_p;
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
  // a particle's label from its creation: it follows the particle through every reordering
  std::vector<std::uint32_t> id;

  // Ghosts are appended after the first n_real particles: ghost g = n_real + k copies real
  // particle origin[k] through image[k].
  std::size_t n_real = 0;
  std::vector<std::uint32_t> origin;
  std::vector<GhostImage<D>> image;

  std::size_t size() const { return x.size(); }
  std::size_t n_ghost() const { return x.size() - n_real; }
  bool has_strength() const { return !S.empty(); }

  void enable_strength() {
    S.assign(size(), Tensor<D>::Zero());
    eps_p.assign(size(), 0.0);
  }

  void resize(std::size_t n) {
    x.resize(n, Vec<D>::Zero());
    v.resize(n, Vec<D>::Zero());
    for (auto* a : {&rho, &e, &alpha, &lambda, &m, &h, &P, &c}) a->resize(n, 0.0);
    if (!F.empty()) F.resize(n, 0.0);
    if (!failed.empty()) failed.resize(n, 0);
    if (has_strength()) {
      S.resize(n, Tensor<D>::Zero());
      eps_p.resize(n, 0.0);
    }
    material.resize(n, 0);
    const std::size_t old = id.size();
    id.resize(n);
    for (std::size_t a = old; a < n; ++a) id[a] = static_cast<std::uint32_t>(a);
  }

  // Drops the ghosts: the real particles alone remain.
  void drop_ghosts() {
    resize(n_real);
    origin.clear();
    image.clear();
  }

  // Refreshes ghost k (an index >= n_real) from its origin, as after a change of the real state.
  void copy_ghost(std::size_t k, std::uint32_t o, const GhostImage<D>& g) {
    x[k] = g.flip.cwiseProduct(x[o]) + g.shift;
    v[k] = g.flip.cwiseProduct(v[o]);
    rho[k] = rho[o];
    e[k] = e[o];
    alpha[k] = alpha[o];
    lambda[k] = lambda[o];
    m[k] = m[o];
    h[k] = h[o];
    P[k] = P[o];
    c[k] = c[o];
    material[k] = material[o];
    id[k] = id[o];
    if (!F.empty()) F[k] = F[o];
    if (!failed.empty()) failed[k] = failed[o];
    if (has_strength()) {
      S[k] = g.flip.asDiagonal() * S[o] * g.flip.asDiagonal();
      eps_p[k] = eps_p[o];
    }
  }

  // Reorders the real particles (ghosts must have been dropped): new particle i is old
  // particle perm[i].
  void permute(const std::vector<std::uint32_t>& perm) {
    auto apply = [&perm](auto& a) {
      if (a.empty()) return;
      auto old = a;
      for (std::size_t i = 0; i < perm.size(); ++i) a[i] = old[perm[i]];
    };
    apply(x); apply(v);
    for (auto* a : {&rho, &e, &alpha, &lambda, &m, &h, &P, &c, &F, &eps_p}) apply(*a);
    apply(S);
    apply(failed);
    apply(material);
    apply(id);
  }
};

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
  // Per neighbour entry k of particle a: the acceleration of a from b is m_b g[k]. Kept so
  // that the step can book the work of these forces with time-centred velocities.
  std::vector<Vec<D>> g;
  // Per-particle factors of the pair terms, for real and ghost particles alike.
  std::vector<double> P_over_rho2, volume;
  std::vector<double> spacing;  // the contact core's s_a (rates.hpp)
  std::vector<double> e_thermal;  // the energy conduction acts on (rates.hpp)
  std::vector<Tensor<D>> S_over_rho2, R_tensile;  // strength; Monaghan's R (2000)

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
