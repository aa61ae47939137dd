// The SPH equations of motion (Eqs. 2.23-2.26) over a half pair list.
//
// Choices where the report is silent or needs care (docs/physics.md):
// - alpha_ab, lambda_ab, c_ab and rho_ab are pair means, so every pair term is antisymmetric
//   and mass, momentum and energy are conserved to round-off by the rates.
// - conductivity uses m_b / rho_ab (Price 2008) and the diffusive sign; Eq. 2.26 as printed
//   would conduct heat from cold to hot.
// - across a material interface there is contact, not cohesion: pressures enter the pair
//   force as max(P, 0) when `contact_no_tension`, and neither conductivity, XSPH nor the
//   Laplacian of e couple two materials.
#pragma once
#include <algorithm>
#include <cmath>

#include "particles/dissipation.hpp"
#include "particles/kernel.hpp"
#include "particles/neighbours.hpp"
#include "particles/particle_set.hpp"

namespace ignis::sph {

struct SphParams {
  double xsph_chi = 0.5;
  bool contact_no_tension = true;
  DissipationParams dissipation;
  // Per material: the specific energy a unit of burn fraction has released (kJ/g). The
  // energy e includes the chemical energy, so at one temperature burnt material has the
  // lower e; conductivity and its switch act on the thermal part e + F q instead, which is
  // e itself for inert material (empty: no reaction anywhere).
  std::vector<double> heat_of_reaction;
};

// The energy that artificial conduction evens out (see SphParams::heat_of_reaction).
template <int D>
inline double thermal_energy(const ParticleSet<D>& p, const SphParams& prm, std::size_t a) {
  if (p.F.empty()) return p.e[a];
  const auto m = static_cast<std::size_t>(p.material[a]);
  return p.e[a] + (m < prm.heat_of_reaction.size() ? p.F[a] * prm.heat_of_reaction[m] : 0.0);
}

template <int D>
void compute_rates(const ParticleSet<D>& p, const PairList& pairs, const SphParams& prm,
                   Rates<D>& r) {
  using K = Wendland<D>;
  const std::size_t n = p.size();
  r.resize(n, pairs.size());
  for (std::size_t a = 0; a < n; ++a) {
    r.v_sig[a] = p.c[a];
    r.P_over_rho2[a] = p.P[a] / (p.rho[a] * p.rho[a]);
    r.volume[a] = p.m[a] / p.rho[a];
    r.e_thermal[a] = thermal_energy(p, prm, a);
  }
  const double eps = prm.dissipation.epsilon;
  const double chi = prm.xsph_chi;

  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::uint32_t a = pairs.i[k], b = pairs.j[k];
    const Vec<D> rab = p.x[a] - p.x[b];
    const double r2 = rab.squaredNorm();
    const double h_ab = 0.5 * (p.h[a] + p.h[b]);
    const double dist = std::sqrt(r2);
    const auto [W, F] = K::value_and_gradient(dist, h_ab);  // grad_a W_ab = rab * F
    if (F == 0.0) continue;
    const Vec<D> vab = p.v[a] - p.v[b];
    const double vdotr = vab.dot(rab);
    const double rho_ab = 0.5 * (p.rho[a] + p.rho[b]);
    const double inv_rho_ab = 1.0 / rho_ab;
    const double c_ab = 0.5 * (p.c[a] + p.c[b]);
    const bool same = p.material[a] == p.material[b];

    double stress = r.P_over_rho2[a] + r.P_over_rho2[b];
    if (!same && prm.contact_no_tension)
      stress = std::max(r.P_over_rho2[a], 0.0) + std::max(r.P_over_rho2[b], 0.0);
    const double Pi = viscosity(0.5 * (p.alpha[a] + p.alpha[b]), c_ab, rho_ab, h_ab, vdotr, r2,
                                eps);
    const double term = stress + Pi;
    const Vec<D> g = -term * F * rab;
    r.g[k] = g;
    r.dv[a] += p.m[b] * g;
    r.dv[b] -= p.m[a] * g;
    const double vF = vdotr * F;
    const double work = 0.5 * term * vF;
    r.de[a] += p.m[b] * work;
    r.de[b] += p.m[a] * work;
    r.drho[a] += p.rho[a] * r.volume[b] * vF;
    r.drho[b] += p.rho[b] * r.volume[a] * vF;

    const double vsig = c_ab - 2.0 * vdotr / std::max(dist, 1e-300);
    r.v_sig[a] = std::max(r.v_sig[a], vsig);
    r.v_sig[b] = std::max(r.v_sig[b], vsig);

    if (!same) continue;
    const double de_ab = r.e_thermal[a] - r.e_thermal[b];
    const double lambda_ab = 0.5 * (p.lambda[a] + p.lambda[b]);
    if (lambda_ab > 0.0) {
      const double cond = lambda_ab * conduction_signal(p.P[a], p.P[b], rho_ab) * de_ab * dist *
                          F * inv_rho_ab;
      r.de_conduction[a] += p.m[b] * cond;
      r.de_conduction[b] -= p.m[a] * cond;
    }
    const double lap = 2.0 * de_ab * F;
    r.lap_e[a] += r.volume[b] * lap;
    r.lap_e[b] -= r.volume[a] * lap;
    if (chi > 0.0) {
      const double w = chi * W * inv_rho_ab;
      r.dx[a] -= p.m[b] * w * vab;
      r.dx[b] += p.m[a] * w * vab;
    }
  }
  for (std::size_t a = 0; a < n; ++a) {
    r.dx[a] += p.v[a];
    r.de[a] += r.de_conduction[a];
  }
}

// The heating rate of the pair forces g of `pairs` if the particles moved with velocities u:
// de_i/dt = -1/2 sum_j m_j g_ij . (u_i - u_j), the same split as Eq. 2.26.
template <int D>
void add_work_rate(const PairList& pairs, const std::vector<Vec<D>>& g, const std::vector<double>& m,
                   const std::vector<Vec<D>>& u, double scale, std::vector<double>& de) {
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::uint32_t a = pairs.i[k], b = pairs.j[k];
    const double w = -0.5 * scale * g[k].dot(u[a] - u[b]);
    de[a] += m[b] * w;
    de[b] += m[a] * w;
  }
}

// d(alpha)/dt and d(lambda)/dt of the variable switches at the current state and rates.
template <int D>
void switch_rates(const ParticleSet<D>& p, const Rates<D>& r, const DissipationParams& d,
                  std::vector<double>& dalpha, std::vector<double>& dlambda) {
  const std::size_t n = p.size();
  dalpha.resize(n);
  dlambda.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    const double tau = p.h[a] / (d.decay_C * r.v_sig[a]);
    const double compression = std::max(r.drho[a] / p.rho[a], 0.0);  // max(-div v, 0)
    dalpha[a] = switch_rate(p.alpha[a], d.alpha_min, d.alpha_max, d.A, d.kappa, compression, tau);
    const double src = conduction_source(p.h[a], r.lap_e[a], r.e_thermal[a], p.c[a], d.epsilon);
    dlambda[a] = switch_rate(p.lambda[a], d.lambda_min, d.lambda_max, d.A_u, d.kappa_u, src, tau);
  }
}

}  // namespace ignis::sph
