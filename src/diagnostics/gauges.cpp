#include "src/diagnostics/gauges.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "particles/kernel.hpp"

namespace ignis::diagnostics {

Gauges::Gauges(std::vector<double> depths_mm, double interval_us, bool follow_material,
               int pellet_material)
    : depth_(std::move(depths_mm)),
      x_(depth_),
      interval_(interval_us),
      follow_(follow_material),
      pellet_(pellet_material),
      P_(depth_.size()),
      F_(depth_.size()),
      P_max_(depth_.size()),
      running_max_(depth_.size(), -std::numeric_limits<double>::infinity()) {}

// Ghosts are held where their origins are.
template <int D>
bool held(const sph::ParticleSet<D>& p, std::size_t b) {
  if (p.held.empty()) return false;
  return b < p.n_real ? p.held[b] != 0 : p.held[p.origin[b - p.n_real]] != 0;
}

// The halo and its images are other ranks' particles: counted there.
template <int D>
bool elsewhere(const sph::ParticleSet<D>& p, std::size_t b) {
  return b >= p.n_real && p.origin[b - p.n_real] >= p.n_real;
}

template <int D>
std::array<double, 4> Gauges::sums(const sph::ParticleSet<D>& p, double x) const {
  using K = sph::Wendland<D>;
  double w_sum = 0, P_sum = 0, v_sum = 0, F_sum = 0;
  const bool burning = !p.F.empty();
  sph::Vec<D> at = sph::Vec<D>::Zero();
  at[0] = x;
  for (std::size_t b = 0; b < p.size(); ++b) {
    const double reach = 2.0 * p.h[b];
    // Held particles (an open boundary's buffer) are outside the computed domain.
    if (p.material[b] != pellet_ || std::abs(p.x[b][0] - x) >= reach || held(p, b) || elsewhere(p, b)) continue;
    const double r = (p.x[b] - at).norm();
    if (r >= reach) continue;
    const double w = p.m[b] / p.rho[b] * K::value(r, p.h[b]);
    w_sum += w;
    P_sum += w * p.P[b];
    v_sum += w * p.v[b][0];
    if (burning) F_sum += w * p.F[b];
  }
  return {w_sum, P_sum, v_sum, F_sum};
}

template <int D>
void Gauges::sample(const sph::ParticleSet<D>& p, double t, const parallel::Comm& comm) {
  const std::size_t G = x_.size();
  std::vector<double> s(4 * G);
  // Each gauge sums in particle order on one thread: the readings do not depend on the
  // thread count.
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t g = 0; g < G; ++g) {
    const auto v = sums(p, x_[g]);
    for (int k = 0; k < 4; ++k) s[4 * g + k] = v[k];
  }
  comm.sum(s);
  std::vector<Reading> now(G);
  for (std::size_t g = 0; g < G; ++g) {
    const double w_sum = s[4 * g];
    const double nan = std::numeric_limits<double>::quiet_NaN();
    now[g] = w_sum == 0.0 ? Reading{nan, 0.0, nan}
                          : Reading{s[4 * g + 1] / w_sum, s[4 * g + 2] / w_sum, s[4 * g + 3] / w_sum};
  }
  if (t_prev_ < 0) {  // the initial state
    prev_ = now;
    t_prev_ = t;
  }
  while (next_ <= t + 1e-12 * std::max(1.0, t)) {
    const double span = t - t_prev_;
    const double w = span > 0 ? (next_ - t_prev_) / span : 1.0;
    t_.push_back(next_);
    for (std::size_t g = 0; g < x_.size(); ++g) {
      const double P = (1 - w) * prev_[g].P + w * now[g].P;
      P_[g].push_back(P);
      F_[g].push_back((1 - w) * prev_[g].F + w * now[g].F);
      const double peak = std::isnan(P) ? running_max_[g] : std::max(running_max_[g], P);
      P_max_[g].push_back(std::isinf(peak) ? std::numeric_limits<double>::quiet_NaN() : peak);
      // The next interval starts at this sample.
      running_max_[g] = std::isnan(P) ? -std::numeric_limits<double>::infinity() : P;
    }
    next_ = static_cast<double>(t_.size()) * interval_;
  }
  // This step's reading belongs to the interval that ends at the next sample. NaN (no pellet
  // particle in reach) does not count.
  for (std::size_t g = 0; g < x_.size(); ++g)
    if (!std::isnan(now[g].P)) running_max_[g] = std::max(running_max_[g], now[g].P);
  if (follow_)
    for (std::size_t g = 0; g < x_.size(); ++g)
      x_[g] += 0.5 * (t - t_prev_) * (prev_[g].v + now[g].v);
  prev_ = std::move(now);
  t_prev_ = t;
}


template void Gauges::sample<1>(const sph::ParticleSet<1>&, double, const parallel::Comm&);
template void Gauges::sample<2>(const sph::ParticleSet<2>&, double, const parallel::Comm&);
template void Gauges::sample<3>(const sph::ParticleSet<3>&, double, const parallel::Comm&);

std::string Gauges::csv_header(Table t) const {
  std::string out = "t_us";
  for (double d : depth_) out += fmt::format(",{}_{:g}mm", t == Table::burn_fraction ? 'F' : 'P', d);
  return out + "\n";
}

std::string Gauges::csv_rows(Table t, std::size_t from) const {
  const auto& cols = t == Table::pressure ? P_ : t == Table::pressure_max ? P_max_ : F_;
  std::string out;
  for (std::size_t k = from; k < t_.size(); ++k) {
    // The shortest form that reads back as the same double: no digit of a sample is lost.
    out += fmt::format("{}", t_[k]);
    for (const auto& col : cols) out += fmt::format(",{}", col[k]);
    out += "\n";
  }
  return out;
}

}  // namespace ignis::diagnostics
