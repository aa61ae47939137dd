#include "src/scene/reaction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "particles/kernel.hpp"

namespace ignis {

namespace {
const Material& reactive(const Material& m) {
  if (!m.explosive() || !m.burn)
    throw std::invalid_argument("material " + m.name + " has no reaction rate to burn with");
  return m;
}
}  // namespace

Reaction::Reaction(const ReactionConfig& cfg, const Material& explosive, int material,
                   double rest_energy)
    : ig_(*reactive(explosive).burn),
      eos_(*explosive.explosive()),
      cfg_(cfg),
      pellet_(material),
      rest_energy_(rest_energy),
      cj_(materials::chapman_jouguet(eos_, rest_energy)),
      front_(cfg.front, cj_.D, material, cj_.P) {}

bool Reaction::detonated() const {
  return cfg_.detonation == DetonationRule::front ? front_.detonated() : first_burnt_.detonated;
}
double Reaction::L_run() const {
  return cfg_.detonation == DetonationRule::front ? front_.L_run() : first_burnt_.L_run;
}
double Reaction::t_det() const {
  return cfg_.detonation == DetonationRule::front ? front_.t_det() : first_burnt_.t_det;
}

template <int D>
void Reaction::burn(sph::ParticleSet<D>& p, const sph::NeighbourList& neighbours, double dt,
                    double t, const parallel::Comm& comm, sph::Halo<D>* halo) {
  const auto crossing = cfg_.land_on_F0max ? materials::F0maxCrossing::land
                                           : materials::F0maxCrossing::step_over;
  const double rho_ignite = eos_.unreacted.rho0 * (1.0 + ig_.a);
  if (cfg_.smoothing) F_old_.assign(p.F.begin(), p.F.begin() + static_cast<long>(p.n_real));
  long step_max = 0;
  // Sub-step counts are integers: their sums are exact in any order, so the statistics do
  // not depend on the thread count.
  double n_sub_sum = 0, reacting = 0;
  const std::size_t n = p.n_real;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : n_sub_sum, reacting) reduction(max : step_max)
  for (std::size_t a = 0; a < n; ++a) {
    if (p.material[a] != pellet_ || p.is_held(a)) continue;  // a held particle keeps its state
    // Unburnt and not compressed past the ignition threshold: every rate term is zero.
    if (p.F[a] == 0.0 && p.rho[a] <= rho_ignite) continue;
    if (p.F[a] >= 1.0) continue;
    const auto r = materials::integrate_burn(ig_, eos_, p.rho[a], p.e[a], p.F[a], dt,
                                             cfg_.substeps_max, crossing);
    p.F[a] = r.F;
    p.P[a] = r.P;
    if (r.n_sub > 0) {
      n_sub_sum += r.n_sub;
      reacting += 1;
      step_max = std::max<long>(step_max, r.n_sub);
    }
  }
  step_max = comm.max(step_max);
  stats_.sum += comm.sum(n_sub_sum);
  stats_.count += comm.sum(reacting);
  if (cfg_.smoothing) {
    // A neighbour on another rank burns there: its copy here takes its new F, as a local
    // neighbour's is (its images keep the F of before, as a serial run's do).
    sph::refresh_halo(halo, p.F, p.n_real);
    smooth(p, neighbours, F_old_);
  }
  stats_.max = std::max(stats_.max, step_max);
  stats_.step_max_sum += static_cast<double>(step_max);
  ++stats_.steps;
  last_step_max_ = step_max;
  double max_F = max_F_, burnt_at = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < p.n_real; ++a) {
    if (p.material[a] != pellet_) continue;
    max_F = std::max(max_F, p.F[a]);
    if (!first_burnt_.detonated && p.F[a] >= 1.0 && std::isinf(burnt_at)) burnt_at = p.x0[a][0];
  }
  max_F_ = comm.max(max_F);
  // The first burnt particle in this rank's order; over ranks, the shallowest of theirs.
  if (!first_burnt_.detonated && !std::isinf(burnt_at = comm.min(burnt_at))) first_burnt_ = {true, burnt_at, t};
  front_.observe(p, t, comm);
}

// Section 4.3: F replaced by its Shepard average (Eq. 2.5) over pellet neighbours, where
// that does not lower it below its value before this step's burn.
template <int D>
void Reaction::smooth(sph::ParticleSet<D>& p, const sph::NeighbourList& neighbours,
                      const std::vector<double>& F_old) {
  using K = sph::Wendland<D>;
  const std::size_t n = p.n_real;
  w_sum_.assign(n, 0.0);
  F_sum_.assign(n, 0.0);
  for (std::size_t a = 0; a < n; ++a) {
    if (p.material[a] != pellet_ || p.is_held(a)) continue;
    double w_sum = p.m[a] / p.rho[a] * K::value(0.0, p.h[a]);
    double F_sum = w_sum * p.F[a];
    for (std::uint32_t k = neighbours.offset[a]; k < neighbours.offset[a + 1]; ++k) {
      const std::uint32_t b = neighbours.index[k];
      if (p.material[b] != pellet_) continue;
      const double w = p.m[b] / p.rho[b] * K::value((p.x[a] - p.x[b]).norm(), 0.5 * (p.h[a] + p.h[b]));
      w_sum += w;
      F_sum += w * p.F[b];
    }
    w_sum_[a] = w_sum;
    F_sum_[a] = F_sum;
  }
  for (std::size_t a = 0; a < n; ++a) {
    if (p.material[a] != pellet_ || p.is_held(a)) continue;
    const double smooth = std::min(1.0, F_sum_[a] / w_sum_[a]);
    p.F[a] = std::max(smooth, F_old[a]);
    p.P[a] = materials::mixture_pressure(eos_, p.rho[a], p.e[a], p.F[a]);
  }
}

double Reaction::f_d() const { return detonated() ? cfg_.L0 / L_run() : max_F_ - 1.0; }

}  // namespace ignis

namespace ignis {
template void Reaction::burn<1>(sph::ParticleSet<1>&, const sph::NeighbourList&, double, double, const parallel::Comm&, sph::Halo<1>*);
template void Reaction::burn<2>(sph::ParticleSet<2>&, const sph::NeighbourList&, double, double, const parallel::Comm&, sph::Halo<2>*);
template void Reaction::burn<3>(sph::ParticleSet<3>&, const sph::NeighbourList&, double, double, const parallel::Comm&, sph::Halo<3>*);
}  // namespace ignis
