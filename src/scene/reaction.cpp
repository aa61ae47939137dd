#include "src/scene/reaction.hpp"

#include <algorithm>

#include "particles/kernel.hpp"

namespace ignis {

Reaction::Reaction(const ReactionConfig& cfg, const materials::HnsEos& eos, int pellet_material,
                   std::vector<double> depth0)
    : ig_(materials::hns4_ignition_growth(cfg.F0max)),
      eos_(eos),
      cfg_(cfg),
      pellet_(pellet_material),
      depth0_(std::move(depth0)) {}

void Reaction::burn(sph::ParticleSet<1>& p, const sph::PairList& pairs, double dt, double t) {
  const auto crossing = cfg_.land_on_F0max ? materials::F0maxCrossing::land
                                           : materials::F0maxCrossing::step_over;
  const double rho_ignite = eos_.unreacted.rho0 * (1.0 + ig_.a);
  if (cfg_.smoothing) F_old_.assign(p.F.begin(), p.F.end());
  long step_max = 0;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    if (p.material[a] != pellet_) continue;
    // Unburnt and not compressed past the ignition threshold: every rate term is zero.
    if (p.F[a] == 0.0 && p.rho[a] <= rho_ignite) continue;
    if (p.F[a] >= 1.0) continue;
    const auto r = materials::integrate_burn(ig_, eos_, p.rho[a], p.e[a], p.F[a], dt,
                                             cfg_.substeps_max, crossing);
    p.F[a] = r.F;
    p.P[a] = r.P;
    if (r.n_sub > 0) {
      stats_.sum += r.n_sub;
      stats_.count += 1;
      step_max = std::max<long>(step_max, r.n_sub);
    }
  }
  if (cfg_.smoothing) smooth(p, pairs, F_old_);
  stats_.max = std::max(stats_.max, step_max);
  stats_.step_max_sum += static_cast<double>(step_max);
  ++stats_.steps;
  last_step_max_ = step_max;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    if (p.material[a] != pellet_) continue;
    max_F_ = std::max(max_F_, p.F[a]);
    if (!detonated_ && p.F[a] >= 1.0) {
      detonated_ = true;
      L_run_ = depth0_[p.id[a]];
      t_det_ = t;
    }
  }
}

// Section 4.3: F replaced by its Shepard average (Eq. 2.5) over pellet neighbours, where
// that does not lower it below its value before this step's burn.
void Reaction::smooth(sph::ParticleSet<1>& p, const sph::PairList& pairs,
                      const std::vector<double>& F_old) {
  using K = sph::Wendland<1>;
  const std::size_t n = p.n_real;
  w_sum_.assign(n, 0.0);
  F_sum_.assign(n, 0.0);
  for (std::size_t a = 0; a < n; ++a) {
    const double w = p.m[a] / p.rho[a] * K::value(0.0, p.h[a]);
    w_sum_[a] = w;
    F_sum_[a] = w * p.F[a];
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto a = pairs.i[k], b = pairs.j[k];
    if (p.material[a] != pellet_ || p.material[b] != pellet_) continue;
    const double W = K::value(std::abs(p.x[a][0] - p.x[b][0]), 0.5 * (p.h[a] + p.h[b]));
    const double wa = p.m[b] / p.rho[b] * W, wb = p.m[a] / p.rho[a] * W;
    w_sum_[a] += wa;
    F_sum_[a] += wa * p.F[b];
    w_sum_[b] += wb;
    F_sum_[b] += wb * p.F[a];
  }
  for (std::size_t a = 0; a < n; ++a) {
    if (p.material[a] != pellet_) continue;
    const double smooth = std::min(1.0, F_sum_[a] / w_sum_[a]);
    p.F[a] = std::max(smooth, F_old[a]);
    p.P[a] = materials::mixture_pressure(eos_, p.rho[a], p.e[a], p.F[a]);
  }
}

double Reaction::f_d() const { return detonated_ ? cfg_.L0 / L_run_ : max_F_ - 1.0; }

}  // namespace ignis
