// Particle storage: structure of arrays, real particles first, ghost copies appended.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ignis::sph {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

// The state that is integrated in time, and what the EOS derives from it (P, c).
template <int D>
struct ParticleSet {
  // integrated state
  std::vector<Vec<D>> x, v;
  std::vector<double> rho, e, alpha, lambda;
  // fixed per particle
  std::vector<double> m, h;
  std::vector<std::int32_t> material;
  // derived by the materials at the current state
  std::vector<double> P, c;
  // burn fraction of reactive materials; empty when the scene has no reaction
  std::vector<double> F;
  // a particle's label from its creation: it follows the particle through every reordering
  std::vector<std::uint32_t> id;

  // Ghosts (symmetry mirrors, halos, inflow buffers) are appended after the first n_real
  // particles; `origin` names the real particle each ghost copies.
  std::size_t n_real = 0;
  std::vector<std::uint32_t> origin;

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    x.resize(n, Vec<D>::Zero());
    v.resize(n, Vec<D>::Zero());
    for (auto* a : {&rho, &e, &alpha, &lambda, &m, &h, &P, &c}) a->resize(n, 0.0);
    if (!F.empty()) F.resize(n, 0.0);
    material.resize(n, 0);
    const std::size_t old = id.size();
    id.resize(n);
    for (std::size_t a = old; a < n; ++a) id[a] = static_cast<std::uint32_t>(a);
  }

  // Reorders every per-particle array: new particle i is old particle perm[i].
  void permute(const std::vector<std::uint32_t>& perm) {
    auto apply = [&perm](auto& a) {
      auto old = a;
      for (std::size_t i = 0; i < perm.size(); ++i) a[i] = old[perm[i]];
    };
    apply(x); apply(v);
    for (auto* a : {&rho, &e, &alpha, &lambda, &m, &h, &P, &c}) apply(*a);
    if (!F.empty()) apply(F);
    apply(material);
    apply(id);
  }
};

// Time derivatives of the integrated state, and the per-particle sums the switches use.
template <int D>
struct Rates {
  std::vector<Vec<D>> dv, dx;          // acceleration; XSPH-corrected velocity (Eq. 2.23)
  std::vector<double> drho, de;        // Eqs. 2.24, 2.26 (de: work and conduction)
  std::vector<double> de_conduction;   // the conduction part of de alone
  std::vector<double> lap_e, v_sig;    // Eq. 2.7 of thermal e (same material); Eq. 2.32
  // Per pair k of the pair list: the acceleration of i is m_j g[k], that of j is -m_i g[k].
  // Kept so that the step can book the work of these forces with time-centred velocities.
  std::vector<Vec<D>> g;
  // Per-particle factors of the pair terms, computed once per evaluation: P/rho^2, m/rho.
  std::vector<double> P_over_rho2, volume;
  std::vector<double> e_thermal;  // the energy conduction acts on (rates.hpp)

  void resize(std::size_t n, std::size_t pairs) {
    dv.assign(n, Vec<D>::Zero());
    dx.assign(n, Vec<D>::Zero());
    for (auto* a : {&drho, &de, &de_conduction, &lap_e, &v_sig}) a->assign(n, 0.0);
    P_over_rho2.resize(n);
    volume.resize(n);
    e_thermal.resize(n);
    g.assign(pairs, Vec<D>::Zero());
  }
};

}  // namespace ignis::sph
