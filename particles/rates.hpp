// The SPH equations of motion (Eqs. 2.23-2.26) over the full neighbour lists.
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
#include <vector>

#include "particles/dissipation.hpp"
#include "particles/kernel.hpp"
#include "particles/neighbours.hpp"
#include "particles/particle_set.hpp"
#include "particles/strength.hpp"

namespace ignis::sph {

struct TensileCorrection {
  bool enabled = false;  // the report leaves it off
  double epsilon = 0.3, exponent = 4;
  double h_over_dx = 1.5;  // the reference spacing of f = W(r) / W(dx)
};

// A short-range repulsion between two particles nearer than half their spacing s_ab
// (a contact core): the report's pair forces fade as r -> 0 with the kernel gradient, and
// vanish where P <= 0, so torn material (P = 0) and a splash in tension can fly through one
// another and pair. The force 2 mu C^2 / s_ab (1 - 2 r / s_ab)^2, mu the reduced mass, is
// a barrier of mu C^2 / 3: it stops any approach slower than 0.8 C. Nearest neighbours sit
// near s_ab apart, so it is silent wherever the particles are in order.
// C is the mean of the two materials' sound speeds at rest, fixed: a core scaled by the
// current c fed on itself in torn Kapton blown back by the products (6.2 at 2.5 um, from
// 0.37 us): its c rises as it thins (5 km/s at 5 % of rho0), the stiffer core flung the
// fragments apart, the work it drew drove e far below zero and c to hundreds of km/s.
// s_a is the particle's spacing at rest, (m / rho_rest)^(1/D), fixed like C: the force is
// then a function of r alone for each pair, a conservative pair potential, so the energy
// the compatible update books in e on approach comes back on parting. A core that grew
// with the current spacing (expansion) caught pairs inside it and pushed them apart on
// the internal energy of expanding products and torn Kapton (e < 0, c^2 < 0 at 0.37 us in
// 6.2 at 2.5 um). A lattice would enter it compressed to half its rest spacing along a
// shock, rho / rho0 = 2 in uniaxial strain; the report's shocks stay below (1.59 at most).
struct ContactCore {
  bool enabled = true;
  double radius = 0.5;  // in units of s_ab
  // Per material, from the scene's initial state (rest_state_of): C, and rho_rest.
  std::vector<double> sound_speed, density;
  double speed_of(int material) const {
    const auto m = static_cast<std::size_t>(material);
    return m < sound_speed.size() ? sound_speed[m] : 0.0;
  }
};

// The core's C and rho_rest per material: the least sound speed and the density of its
// particles in the initial state, where each material is at rest in one state (the
// ambient gas of a blast).
template <int D>
void rest_state_of(const ParticleSet<D>& p, ContactCore& core) {
  core.sound_speed.clear();
  core.density.clear();
  for (std::size_t a = 0; a < p.n_real; ++a) {
    const auto m = static_cast<std::size_t>(p.material[a]);
    if (m >= core.sound_speed.size()) {
      core.sound_speed.resize(m + 1, std::numeric_limits<double>::infinity());
      core.density.resize(m + 1, 0.0);
    }
    core.sound_speed[m] = std::min(core.sound_speed[m], p.c[a]);
    core.density[m] = std::max(core.density[m], p.rho[a]);
  }
  for (double& c : core.sound_speed)
    if (!std::isfinite(c)) c = 0.0;  // a material index without particles
}

// s_a = (m_a / rho_rest)^(1/D); 0 (no core) for a material the scene did not describe.
template <int D>
double contact_spacing(const ContactCore& core, int material, double m) {
  const auto k = static_cast<std::size_t>(material);
  if (k >= core.density.size() || core.density[k] <= 0.0) return 0.0;
  const double v = m / core.density[k];
  if constexpr (D == 1) return v;
  else if constexpr (D == 2) return std::sqrt(v);
  else return std::cbrt(v);
}

struct SphParams {
  double xsph_chi = 0.5;
  bool contact_no_tension = true;
  ContactCore core;
  bool skip_rest = true;  // skip the particles of the region still at rest (rest_region.hpp)
  DissipationParams dissipation;
  // Per material: the specific energy a unit of burn fraction has released (kJ/g). The
  // energy e includes the chemical energy, so at one temperature burnt material has the
  // lower e; conductivity and its switch act on the thermal part e + F q instead, which is
  // e itself for inert material (empty: no reaction anywhere).
  std::vector<double> heat_of_reaction;
  std::vector<StrengthParams> strength;  // per material; empty or inactive: no strength
  TensileCorrection tensile;
  // 0: every particle keeps its smoothing length. > 0: h follows the density,
  // h = h_eta (m / rho)^(1/D), so a particle keeps about the same number of neighbours as
  // the material compresses or expands (standard SPH; the report's 2D solution a).
  // The largest h it may reach: expanding material (a free surface, a vacuum) would
  // otherwise grow h without bound, and with it the neighbour search.
  double h_eta = 0, h_max = std::numeric_limits<double>::infinity();
};

// The smoothing length of a particle of mass m at density rho when h follows the density.
template <int D>
double smoothing_length(const SphParams& prm, double m, double rho) {
  const double v = m / rho;
  double h;
  if constexpr (D == 1) h = prm.h_eta * v;
  else if constexpr (D == 2) h = prm.h_eta * std::sqrt(v);
  else h = prm.h_eta * std::cbrt(v);
  return std::min(h, prm.h_max);
}

// The energy that artificial conduction evens out (see SphParams::heat_of_reaction).
template <int D>
inline double thermal_energy(const ParticleSet<D>& p, const SphParams& prm, std::size_t a) {
  if (p.F.empty()) return p.e[a];
  const auto m = static_cast<std::size_t>(p.material[a]);
  return p.e[a] + (m < prm.heat_of_reaction.size() ? p.F[a] * prm.heat_of_reaction[m] : 0.0);
}

inline const StrengthParams* strength_of(const SphParams& prm, int material) {
  const auto m = static_cast<std::size_t>(material);
  return m < prm.strength.size() && prm.strength[m].active() ? &prm.strength[m] : nullptr;
}

// The per-particle factors of the pair terms, for real and ghost particles.
template <int D>
void particle_factors(const ParticleSet<D>& p, const SphParams& prm, Rates<D>& r) {
  const std::size_t n = p.size();
  const bool tensile = prm.tensile.enabled;
  if (tensile) r.R_tensile.resize(n);
  const bool core = prm.core.enabled;
  if (core) r.spacing.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    const double inv_rho2 = 1.0 / (p.rho[a] * p.rho[a]);
    r.P_over_rho2[a] = p.P[a] * inv_rho2;
    r.volume[a] = p.m[a] / p.rho[a];
    if (core) r.spacing[a] = contact_spacing<D>(prm.core, p.material[a], p.m[a]);
    r.e_thermal[a] = thermal_energy(p, prm, a);
    if (p.has_strength()) r.S_over_rho2[a] = p.S[a] * inv_rho2;
    if (tensile) {
      Tensor<D> sigma = -r.P_over_rho2[a] * Tensor<D>::Identity();
      if (p.has_strength()) sigma += r.S_over_rho2[a];
      r.R_tensile[a] = artificial_stress<D>(sigma, prm.tensile.epsilon);
    }
  }
}

// A particle marked in `skip` (at rest in a region at rest, rest_region.hpp) gets the rates
// the sums would give it: zero, with v_sig = c; it has no neighbour to be closest to.
template <int D>
void compute_rates(const ParticleSet<D>& p, const NeighbourList& nl, const SphParams& prm,
                   Rates<D>& r, const std::uint8_t* skip = nullptr) {
  using K = Wendland<D>;
  const std::size_t n = p.n_real;
  const bool strength = p.has_strength();
  const bool has_failed = !p.failed.empty();
  r.resize(n, p.size(), nl.entries(), strength);
  particle_factors(p, prm, r);
  const double eps = prm.dissipation.epsilon;
  const double chi = prm.xsph_chi;
  const bool core = prm.core.enabled;
  const TensileCorrection& tc = prm.tensile;
  const double v_ref = 1.0 / tc.h_over_dx;  // W(dx) at v = dx / h
  const double inv_W_ref = 1.0 / ((2.0 - v_ref) * (2.0 - v_ref) * (2.0 - v_ref) * (2.0 - v_ref) *
                                  (1.0 + 2.0 * v_ref) * K::C);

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
    const StrengthParams* str = strength ? strength_of(prm, p.material[a]) : nullptr;
    for (std::uint32_t k = nl.offset[a]; k < nl.offset[a + 1]; ++k) {
      const std::uint32_t b = nl.index[k];
      const Vec<D> rab = p.x[a] - p.x[b];
      const double r2 = rab.squaredNorm();
      closest2 = std::min(closest2, r2);
      const double h_ab = 0.5 * (p.h[a] + p.h[b]);
      const double dist = std::sqrt(r2);
      const double inv_dist = 1.0 / dist;
      const auto [W, F] = K::value_and_gradient(dist, h_ab);  // grad_a W_ab = rab * F
      const Vec<D> vab = p.v[a] - p.v[b];
      const double vdotr = vab.dot(rab);
      const double rho_ab = 0.5 * (p.rho[a] + p.rho[b]);
      const double inv_rho_ab = 1.0 / rho_ab;
      const double c_ab = 0.5 * (p.c[a] + p.c[b]);
      const bool same = p.material[a] == p.material[b];
      // A torn particle is cut off from its neighbours by cracks: they push it, never pull.
      const bool torn = has_failed && (p.failed[a] | p.failed[b]);
      const bool coupled = (same && !torn) || !prm.contact_no_tension;

      const double Pi = viscosity(0.5 * (p.alpha[a] + p.alpha[b]), c_ab, inv_rho_ab, h_ab,
                                  vdotr, r2, eps);
      const double pressure = coupled ? r.P_over_rho2[a] + r.P_over_rho2[b]
                                      : std::max(r.P_over_rho2[a], 0.0) +
                                            std::max(r.P_over_rho2[b], 0.0);
      Vec<D> g = -(pressure + Pi) * F * rab;
      if (strength && coupled && (str || strength_of(prm, p.material[b])))
        g += F * ((r.S_over_rho2[a] + r.S_over_rho2[b]) * rab);
      if (core) {
        const double s_ab = 0.5 * (r.spacing[a] + r.spacing[b]);
        const double r_core = prm.core.radius * s_ab;
        if (dist < r_core) {
          const double depth = 1.0 - dist / r_core;
          const double C = 0.5 * (prm.core.speed_of(p.material[a]) + prm.core.speed_of(p.material[b]));
          g += (2.0 * C * C * depth * depth / (s_ab * (p.m[a] + p.m[b]) * dist)) * rab;
        }
      }
      if (tc.enabled && same) {
        const double f = W * K::h_pow_D(h_ab) * inv_W_ref;
        g += (F * std::pow(f, tc.exponent)) * ((r.R_tensile[a] + r.R_tensile[b]) * rab);
      }
      r.g[k] = g;
      dv += p.m[b] * g;
      work -= 0.5 * p.m[b] * vab.dot(g);
      const double vF = vdotr * F;
      dlnrho += r.volume[b] * vF;
      v_sig = std::max(v_sig, c_ab - 2.0 * vdotr * inv_dist);

      if (!same) continue;
      const double de_ab = r.e_thermal[a] - r.e_thermal[b];
      const double lambda_ab = 0.5 * (p.lambda[a] + p.lambda[b]);
      if (lambda_ab > 0.0)
        cond += p.m[b] * lambda_ab * conduction_signal(p.P[a], p.P[b], inv_rho_ab) * de_ab *
                dist * F * inv_rho_ab;
      lap += r.volume[b] * 2.0 * de_ab * F;
      if (chi > 0.0) xsph -= (p.m[b] * chi * W * inv_rho_ab) * vab;
      if (str) grad_v -= (r.volume[b] * F) * (vab * rab.transpose());
    }
    r.dv[a] = dv;
    r.dx[a] = p.v[a] + xsph;
    r.dlnrho[a] = dlnrho;
    r.de_conduction[a] = cond;
    r.de[a] = work + cond;
    r.lap_e[a] = lap;
    r.v_sig[a] = v_sig;
    r.closest[a] = std::sqrt(closest2);
    if (str) r.dS[a] = deviatoric_rate<D>(grad_v, p.S[a], str->G);
  }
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
