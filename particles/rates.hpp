// The SPH equations of motion (Eqs. 2.23-2.26) over the full neighbour lists: the loop
// over pairs, calling the pure pair terms of pair_terms.hpp. The optional terms (strength,
// contact core, tensile correction, conduction, XSPH) are chosen once per call: the loop is
// a template on the set of them (PairTerms), so a scene pays only for the terms it has.
//
// Each real particle gathers its own sums, so the loop is threaded without races and its
// results do not depend on the number of threads. Every pair term is computed from
// symmetric pair means (a + b is exact in either order), so the entries of a and b for one
// pair are exact negatives: mass, momentum and energy are conserved to round-off.
//
// Choices where the report is silent or needs care (docs/physics.md):
// - alpha_ab, lambda_ab, c_ab and rho_ab are pair means.
// - conductivity uses m_b / rho_ab (Price 2008) and the diffusive sign; Eq. 2.26 as printed
//   would conduct heat from cold to hot.
// - across a material interface there is contact, not cohesion: pressures enter the pair
//   force as max(P, 0) and no deviatoric stress is transmitted (frictionless contact) when
//   `contact_no_tension`; neither conductivity, XSPH, the Laplacian of e nor the velocity
//   gradient couple two materials. A pair with a failed (torn) particle is in contact too.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "particles/dissipation.hpp"
#include "particles/halo.hpp"
#include "particles/kernel.hpp"
#include "particles/neighbours.hpp"
#include "particles/pair_terms.hpp"
#include "particles/particle_set.hpp"
#include "particles/sph_params.hpp"
#include "particles/strength.hpp"

namespace ignis::sph {

// The energy that artificial conduction evens out (see SphParams::heat_of_reaction).
template <int D>
inline double thermal_energy(const ParticleSet<D>& p, const SphParams& prm, std::size_t a) {
  if (p.F.empty()) return p.e[a];
  return p.e[a] + p.F[a] * prm.materials[static_cast<std::size_t>(p.material[a])].heat_of_reaction;
}

inline const StrengthParams* strength_of(const SphParams& prm, int material) {
  const StrengthParams& s = prm.materials[static_cast<std::size_t>(material)].strength;
  return s.active() ? &s : nullptr;
}

inline double rest_sound_speed(const SphParams& prm, int material) {
  return prm.materials[static_cast<std::size_t>(material)].rest_sound_speed;
}

// The per-particle factors of the pair terms, for real and ghost particles.
template <int D>
void particle_factors(const ParticleSet<D>& p, const SphParams& prm, Rates<D>& r) {
  const std::size_t n = p.size();
  const bool tensile = prm.tensile.enabled;
  if (tensile) r.R_tensile.resize(n);
  const bool core = prm.core.enabled;
  if (core) r.spacing.resize(n);
  const bool moment = D == 1 && prm.moment_correction;
  if (moment) r.inv_moment.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    const double inv_rho2 = 1.0 / (p.rho[a] * p.rho[a]);
    r.P_over_rho2[a] = p.P[a] * inv_rho2;
    r.volume[a] = p.m[a] / p.rho[a];
    if (moment) r.inv_moment[a] = 1.0 / lattice_moment_1d(std::max(p.h[a] / r.volume[a], 1.0));
    if (core) r.spacing[a] = contact_spacing<D>(prm.materials[static_cast<std::size_t>(p.material[a])], p.m[a]);
    r.e_thermal[a] = thermal_energy(p, prm, a);
    if (p.has_strength()) r.S_over_rho2[a] = p.S[a] * inv_rho2;
    if (tensile) {
      Tensor<D> sigma = -r.P_over_rho2[a] * Tensor<D>::Identity();
      if (p.has_strength()) sigma += r.S_over_rho2[a];
      r.R_tensile[a] = artificial_stress<D>(sigma, prm.tensile.epsilon);
    }
  }
}

// 1 / each side's half moment of every particle (SphParams::moment_by_side; 1D; after
// particle_factors, whose volumes and lattice moments it takes): over the
// neighbours on that side, -sum V_b r_ab^2 F_ab with h_ab the pair's mean, where a neighbour
// is of another level (its mass more than sqrt 2 times larger or smaller: a seam) and
// material fills the side (sum V_b W_ab plus half of the particle's own V_a W(0) at least
// 0.45); elsewhere 1 / the lattice's moment, as without sides. Measured everywhere, the sides
// changed the flyer's free back face: the first particles inside it took larger forces as it
// expanded, and released Kapton went to c^2 < 0 in five of six 1D reactive runs. The images'
// from their origins (a mirror's sides swapped); a 1D run has no halo (one rank).
template <int D>
void side_moments(const ParticleSet<D>& p, const NeighbourList& nl, Rates<D>& r) {
  const std::size_t n = p.n_real;
  for (auto& v : r.inv_moment_side) v.resize(p.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < n; ++a) {
    double M[2] = {0, 0}, Z[2] = {0, 0};
    bool seam = false;
    for (std::uint32_t k = nl.offset[a]; k < nl.offset[a + 1]; ++k) {
      const std::uint32_t b = nl.index[k];
      seam = seam || p.m[b] > std::numbers::sqrt2 * p.m[a] || p.m[a] > std::numbers::sqrt2 * p.m[b];
      const double dx = p.x[b][0] - p.x[a][0];
      const double dist = std::abs(dx);
      const auto [W, F] = Wendland<D>::value_and_gradient(dist, 0.5 * (p.h[a] + p.h[b]));
      const int side = dx > 0 ? 1 : 0;
      M[side] -= r.volume[b] * dist * dist * F;
      Z[side] += r.volume[b] * W;
    }
    const double own = 0.5 * r.volume[a] * Wendland<D>::value(0.0, p.h[a]);
    for (int s = 0; s < 2; ++s)
      r.inv_moment_side[s][a] = seam && Z[s] + own >= 0.45 && M[s] > 0 ? 0.5 / M[s] : r.inv_moment[a];
  }
  for (std::size_t k = p.n_halo; k < p.n_ghost(); ++k) {
    const std::size_t o = p.origin[k];
    const bool mirrored = p.image[k].flip[0] < 0;
    const double lower = r.inv_moment_side[0][o], upper = r.inv_moment_side[1][o];
    r.inv_moment_side[0][n + k] = mirrored ? upper : lower;
    r.inv_moment_side[1][n + k] = mirrored ? lower : upper;
  }
}

// The flags of the optional pair terms, fixed for one evaluation: the pair loop is compiled
// for each set, so that a scene without (say) strength pays nothing for it.
struct PairTerms {
  bool strength = false;    // deviatoric stress force and velocity gradient (dS/dt)
  bool core = false;        // the contact core
  bool tensile = false;     // Monaghan's tensile correction
  bool conduction = false;  // artificial conduction: some particle has lambda > 0
  bool xsph = false;        // chi > 0
  bool reconstruct = false; // the viscosity sees the limited reconstruction of v_ab
};

template <int D>
PairTerms pair_terms_of(const ParticleSet<D>& p, const SphParams& prm) {
  return {p.has_strength(), prm.core.enabled, prm.tensile.enabled,
          std::any_of(p.lambda.begin(), p.lambda.end(), [](double l) { return l > 0.0; }),
          prm.xsph_chi > 0.0, prm.dissipation.reconstruct};
}

// dv_k/dx_l of every particle (ghosts from their origin's, through the image) and its local
// spacing (m / rho)^(1/D) when `spacing` (only the reconstruction needs it), for the
// viscosity's reconstruction and the Cullen-Dehnen switch:
// the SPH gradient -sum_b V_b F v_ab r_ab^T over all neighbours (the flow's, across
// materials too). A particle marked in `skip` is at rest among particles at rest: zero.
template <int D>
void velocity_gradients(const ParticleSet<D>& p, const NeighbourList& nl, Rates<D>& r,
                        const std::uint8_t* skip, bool spacing, Halo<D>* halo = nullptr) {
  const std::size_t n = p.n_real;
  r.grad_v.resize(p.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < n; ++a) {
    Tensor<D> grad = Tensor<D>::Zero();
    if (!(skip && skip[a]))
      for (std::uint32_t k = nl.offset[a]; k < nl.offset[a + 1]; ++k) {
        const std::uint32_t b = nl.index[k];
        const Vec<D> rab = p.x[a] - p.x[b];
        const double h_ab = 0.5 * (p.h[a] + p.h[b]);
        const double F = Wendland<D>::value_and_gradient(rab.norm(), h_ab).F;
        grad += pair::velocity_gradient<D>(p.m[b] / p.rho[b], F, p.v[a] - p.v[b], rab);
      }
    r.grad_v[a] = grad;
  }
  refresh_halo(halo, r.grad_v, n);  // before the images, some of which are the halo's
  for (std::size_t k = p.n_halo; k < p.n_ghost(); ++k)
    r.grad_v[n + k] = imaged<D>(r.grad_v[p.origin[k]], GhostRule::tensor, p.image[k]);
  if (!spacing) return;
  r.local_spacing.resize(p.size());
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < p.size(); ++a) {
    const double volume = p.m[a] / p.rho[a];
    if constexpr (D == 1) r.local_spacing[a] = volume;
    else if constexpr (D == 2) r.local_spacing[a] = std::sqrt(volume);
    else r.local_spacing[a] = std::cbrt(volume);
  }
}

// The loop over the real particles and their neighbours for one set of pair terms T.
// A particle marked in `skip` (at rest in a region at rest, rest_region.hpp) gets the rates
// the sums would give it: zero, with v_sig = c; it has no neighbour to be closest to.
template <int D, PairTerms T>
void pair_loop(const ParticleSet<D>& p, const NeighbourList& nl, const SphParams& prm,
               Rates<D>& r, const std::uint8_t* skip) {
  using K = Wendland<D>;
  const std::size_t n = p.n_real;
  const bool has_failed = !p.failed.empty();
  const double eps = prm.dissipation.epsilon;
  const double beta_ratio = prm.dissipation.beta_ratio;
  const double chi = prm.xsph_chi;
  const double core_radius = prm.core.radius;
  const double tensile_exponent = prm.tensile.exponent;
  const double inv_W_ref = T.tensile ? pair::tensile_reference<D>(prm.tensile.h_over_dx) : 0.0;
  const bool own_work = prm.own_work;
  const bool moment = D == 1 && prm.moment_correction;
  const bool by_side = moment && prm.moment_by_side;
  const auto expansion = prm.dissipation.expansion;
  const double expansion_F = prm.dissipation.expansion_F;
  const double* F_burn = p.F.empty() ? nullptr : p.F.data();

#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < n; ++a) {
    if (skip && skip[a]) {  // r.resize zeroed dv, dx, dS and the sums
      r.v_sig[a] = p.c[a];
      r.closest[a] = std::numeric_limits<double>::infinity();
      continue;
    }
    Vec<D> dv = Vec<D>::Zero(), xsph = Vec<D>::Zero();
    Tensor<D> grad_v = Tensor<D>::Zero();
    double dlnrho = 0, work = 0, cond = 0, lap = 0, v_sig = p.c[a];
    double closest2 = std::numeric_limits<double>::infinity();
    const StrengthParams* str = T.strength ? strength_of(prm, p.material[a]) : nullptr;
    const double C_a = T.core ? rest_sound_speed(prm, p.material[a]) : 0.0;
    for (std::uint32_t k = nl.offset[a]; k < nl.offset[a + 1]; ++k) {
      const std::uint32_t b = nl.index[k];
      const Vec<D> rab = p.x[a] - p.x[b];
      const double r2 = rab.squaredNorm();
      closest2 = std::min(closest2, r2);
      const double h_ab = 0.5 * (p.h[a] + p.h[b]);
      const double dist = std::sqrt(r2);
      const double inv_dist = 1.0 / dist;
      auto [W, F] = K::value_and_gradient(dist, h_ab);  // grad_a W_ab = rab * F
      if (by_side) {
        const int toward_b = p.x[b][0] > p.x[a][0] ? 1 : 0;
        F *= 0.5 * (r.inv_moment_side[toward_b][a] + r.inv_moment_side[1 - toward_b][b]);
      } else if (moment) {
        F *= 0.5 * (r.inv_moment[a] + r.inv_moment[b]);
      }
      const Vec<D> vab = p.v[a] - p.v[b];
      const double vdotr = vab.dot(rab);
      const double rho_ab = 0.5 * (p.rho[a] + p.rho[b]);
      const double inv_rho_ab = 1.0 / rho_ab;
      const double c_ab = 0.5 * (p.c[a] + p.c[b]);
      const bool same = p.material[a] == p.material[b];
      // A torn particle is cut off from its neighbours by cracks: they push it, never pull.
      const bool torn = has_failed && (p.failed[a] | p.failed[b]);
      const bool coupled = (same && !torn) || !prm.contact_no_tension;

      double vdotr_visc = vdotr;
      if constexpr (T.reconstruct)
        vdotr_visc = pair::reconstructed_approach<D>(
            vab, rab, r.grad_v[a], r.grad_v[b],
            dist / (0.5 * (r.local_spacing[a] + r.local_spacing[b])));
      const double alpha_ab = 0.5 * (p.alpha[a] + p.alpha[b]);
      double Pi = viscosity(alpha_ab, beta_ratio, c_ab, inv_rho_ab, h_ab, vdotr_visc, r2, eps);
      if (coupled && vdotr_visc > 0.0 && dissipates_expansion(expansion, expansion_F, F_burn, a, b))
        Pi = expansion_viscosity(alpha_ab, c_ab, inv_rho_ab, vdotr_visc, inv_dist);
      Vec<D> g = pair::pressure_force<D>(r.P_over_rho2[a], r.P_over_rho2[b], Pi, F, rab, coupled);
      Vec<D> shift = Vec<D>::Zero();  // the own split's (SphParams::own_work)
      if (own_work) shift = pair::own_pressure_shift<D>(r.P_over_rho2[a], r.P_over_rho2[b], F, rab, coupled);
      if constexpr (T.strength)
        if (coupled && (str || strength_of(prm, p.material[b]))) {
          g += pair::strength_force<D>(r.S_over_rho2[a], r.S_over_rho2[b], F, rab);
          if (own_work) shift += pair::own_strength_shift<D>(r.S_over_rho2[a], r.S_over_rho2[b], F, rab);
        }
      // The core only within its reach: adding its zero would turn a -0 of g into +0.
      if constexpr (T.core)
        if (pair::in_contact_core(dist, core_radius, r.spacing[a], r.spacing[b]))
          g += pair::contact_core_force<D>(rab, dist, core_radius, r.spacing[a], r.spacing[b],
                                           p.m[a], p.m[b], C_a,
                                           rest_sound_speed(prm, p.material[b]));
      if constexpr (T.tensile)
        if (same)
          g += pair::tensile_force<D>(W, h_ab, inv_W_ref, tensile_exponent, F, r.R_tensile[a],
                                      r.R_tensile[b], rab);
      dv += p.m[b] * g;
      if (own_work) g += shift;
      r.g[k] = g;
      work += pair::work_rate<D>(p.m[b], vab, g);
      dlnrho += pair::density_rate(r.volume[b], vdotr, F);
      v_sig = std::max(v_sig,
                       pair::signal_speed(c_ab, vdotr, inv_dist, beta_ratio * alpha_ab, alpha_ab));

      if (!same) continue;
      const double de_ab = r.e_thermal[a] - r.e_thermal[b];
      if constexpr (T.conduction) {
        const double lambda_ab = 0.5 * (p.lambda[a] + p.lambda[b]);
        if (lambda_ab > 0.0)
          cond += pair::conduction_rate(p.m[b], lambda_ab, p.P[a], p.P[b], inv_rho_ab, de_ab,
                                        dist, F);
      }
      lap += pair::energy_laplacian(r.volume[b], de_ab, F);
      if constexpr (T.xsph) xsph += pair::xsph_velocity<D>(p.m[b], chi, W, inv_rho_ab, vab);
      if constexpr (T.strength)
        if (str) grad_v += pair::velocity_gradient<D>(r.volume[b], F, vab, rab);
    }
    r.dv[a] = dv;
    r.dx[a] = p.v[a] + xsph;
    r.dlnrho[a] = dlnrho;
    r.de_conduction[a] = cond;
    r.de[a] = work + cond;
    r.lap_e[a] = lap;
    r.v_sig[a] = v_sig;
    r.closest[a] = std::sqrt(closest2);
    if constexpr (T.strength)
      if (str) r.dS[a] = deviatoric_rate<D>(grad_v, p.S[a], str->G);
  }
}

// Calls f.template operator()<T>() with the compile-time PairTerms T equal to `want`, built
// up one flag at a time (the flags in the order of PairTerms' members).
template <PairTerms T = PairTerms{}, int Flag = 0, class Fn>
void with_pair_terms(const PairTerms& want, Fn&& f) {
  if constexpr (Flag == 6) {
    f.template operator()<T>();
  } else {
    constexpr auto set = [](PairTerms t, bool on) {
      if constexpr (Flag == 0) t.strength = on;
      else if constexpr (Flag == 1) t.core = on;
      else if constexpr (Flag == 2) t.tensile = on;
      else if constexpr (Flag == 3) t.conduction = on;
      else if constexpr (Flag == 4) t.xsph = on;
      else t.reconstruct = on;
      return t;
    };
    const bool on = Flag == 0   ? want.strength
                    : Flag == 1 ? want.core
                    : Flag == 2 ? want.tensile
                    : Flag == 3 ? want.conduction
                    : Flag == 4 ? want.xsph
                                : want.reconstruct;
    if (on) with_pair_terms<set(T, true), Flag + 1>(want, f);
    else with_pair_terms<set(T, false), Flag + 1>(want, f);
  }
}

// The rates of the real particles of p over the neighbour lists nl (see pair_loop); the
// optional pair terms are chosen here, once per call. `gradients_ready`: r holds the
// velocity gradients of this state already (velocity_gradients).
template <int D>
void compute_rates(const ParticleSet<D>& p, const NeighbourList& nl, const SphParams& prm,
                   Rates<D>& r, const std::uint8_t* skip = nullptr, bool gradients_ready = false) {
  r.resize(p.n_real, p.size(), nl.entries(), p.has_strength());
  particle_factors(p, prm, r);
  if (D == 1 && prm.moment_correction && prm.moment_by_side) side_moments(p, nl, r);
  if (prm.dissipation.reconstruct && !gradients_ready) velocity_gradients(p, nl, r, skip, true);
  with_pair_terms(pair_terms_of(p, prm),
                  [&]<PairTerms T>() { pair_loop<D, T>(p, nl, prm, r, skip); });
}

// The heating rate of pair forces g (entries of `nl`) if the particles moved with velocities
// u of the real particles (ghosts see theirs through their image):
// de_a/dt = -1/2 sum_b m_b g_ab . (u_a - u_b), the split of Eq. 2.26.
template <int D>
void add_work_rate(const NeighbourList& nl, const std::vector<Vec<D>>& g,
                   const std::vector<double>& m, const std::vector<Vec<D>>& u, std::size_t n_real,
                   const std::vector<std::uint32_t>& origin,
                   const std::vector<GhostImage<D>>& image, std::vector<double>& de) {
  const std::size_t n = nl.particles();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < n; ++a) {
    double w = 0;
    for (std::uint32_t k = nl.offset[a]; k < nl.offset[a + 1]; ++k) {
      const std::uint32_t b = nl.index[k];
      const bool ghost = b >= n_real;
      const std::uint32_t o = ghost ? origin[b - n_real] : b;  // ghosts are renewed per step
      const Vec<D> ub = ghost ? Vec<D>(image[b - n_real].flip.cwiseProduct(u[o])) : u[b];
      w -= 0.5 * m[o] * g[k].dot(u[a] - ub);
    }
    de[a] += w;
  }
}

// d(alpha)/dt and d(lambda)/dt of the variable switches at the current state and rates.
template <int D>
void switch_rates(const ParticleSet<D>& p, const Rates<D>& r, const DissipationParams& d,
                  std::vector<double>& dalpha, std::vector<double>& dlambda) {
  const std::size_t n = p.n_real;
  dalpha.resize(n);
  dlambda.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    const double tau = p.h[a] / (d.decay_C * r.v_sig[a]);
    const double compression = std::max(r.dlnrho[a], 0.0);  // max(-div v, 0)
    dalpha[a] = switch_rate(p.alpha[a], d.alpha_min, d.alpha_max, d.A, d.kappa, compression, tau);
    const double src = conduction_source(p.h[a], r.lap_e[a], r.e_thermal[a], p.c[a], d.epsilon);
    dlambda[a] = switch_rate(p.lambda[a], d.lambda_min, d.lambda_max, d.A_u, d.kappa_u, src, tau);
  }
}

}  // namespace ignis::sph
