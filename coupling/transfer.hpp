// The transfer of a particle set's state onto a new particle set (issue 12's regularisation):
// each old particle's amounts go to the new particles of its material in proportion to the
// overlap of their cells (transfer_by_overlap, below). Every weight is non-negative and each
// old particle's weights sum to one, so:
// - mass (per material), momentum, total energy and reacted mass m F are conserved to
//   round-off;
// - every intensive field (the registry's Transfer::intensive: v, F, S, eps_p, alpha, ...)
//   is a mass-weighted mean of old values, so F stays in [0, 1] and a convex yield surface
//   holds the mean of stresses inside it (the caller returns S to its material's own
//   surface, whose hardening may differ: particles/strength.hpp's radial_return);
// - the density is the new mass over its share of the old volume m / rho;
// - the kinetic energy the averaging of velocities removes becomes heat in e (reported).
// New particles get new ids (numbered on from the old set's next_id, or the caller's own,
// where it numbered them: `numbered`); the caller's `to` holds their positions, smoothing
// lengths and materials (the registry's Transfer::placed and the material label). A new particle that
// receives no mass (no old cell of its material overlaps it) is removed.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "particles/particle_set.hpp"

namespace ignis::coupling {

struct TransferReport {
  double kinetic_to_heat = 0;  // the kinetic energy turned into heat (mass x velocity^2)
  std::size_t orphans = 0;     // old particles whose leaf held no new particle of their material
  std::size_t dropped = 0;     // new particles removed for want of mass
};

// One old particle's share for one new particle: `weight` of old particle `from`'s amounts
// go to new particle `to`; each old particle's weights sum to one.
struct Weight {
  std::uint32_t from;
  std::int64_t to;
  double weight;
};

// The new particles' state from the old ones' amounts and the weights (the rules at the top
// of this file); new particles without mass are removed, the rest take new ids. A value all
// of a new particle's sources share is copied exactly, not averaged: a uniform state stays
// bit for bit what it was (its rest state is recognised as such afterwards).
template <int D>
void apply_weights(const sph::ParticleSet<D>& from, sph::ParticleSet<D>& to, const std::vector<Weight>& pairs,
                   TransferReport& report, bool numbered = false) {
  using Set = sph::ParticleSet<D>;
  const std::size_t n_new = to.size();
  constexpr std::int64_t none = -1;
  std::vector<std::int64_t> first(n_new, none);  // a source of each new particle
  std::vector<double> mass(n_new, 0.0), volume(n_new, 0.0), total_energy(n_new, 0.0), failed_mass(n_new, 0.0);
  std::vector<std::uint8_t> same_rho(n_new, 1), same_e(n_new, 1);
  for (const auto& w : pairs) {
    const std::size_t a = w.from, j = static_cast<std::size_t>(w.to);
    if (first[j] == none) first[j] = static_cast<std::int64_t>(a);
    const auto f = static_cast<std::size_t>(first[j]);
    same_rho[j] &= from.rho[a] == from.rho[f];
    same_e[j] &= from.e[a] == from.e[f] && from.v[a] == from.v[f];
    const double m = w.weight * from.m[a];
    mass[j] += m;
    volume[j] += m / from.rho[a];
    total_energy[j] += m * (from.e[a] + 0.5 * from.v[a].squaredNorm());
    if (!from.failed.empty() && from.failed[a]) failed_mass[j] += m;
  }
  // Every intensive field: the mass-weighted mean over what each new particle received; the
  // initial position: the new position less the mean displacement x - x0.
  std::apply([&](const auto&... fl) {
    auto mean_of = [&](const auto& field) {
      const bool lagrangian = field.transfer == sph::Transfer::lagrangian;
      if (field.transfer != sph::Transfer::intensive && !lagrangian) return;
      const auto& old_values = from.*(field.member);
      auto& new_values = to.*(field.member);
      using T = typename std::remove_reference_t<decltype(old_values)>::value_type;
      if (old_values.empty()) return;
      auto value = [&](std::size_t a) -> T {
        if constexpr (std::is_same_v<T, sph::Vec<D>>)
          if (lagrangian) return from.x[a] - old_values[a];
        return old_values[a];
      };
      std::vector<T> sum(n_new, sph::zero_value<T>());
      std::vector<std::uint8_t> same(n_new, 1);
      for (const auto& w : pairs) {
        const auto j = static_cast<std::size_t>(w.to);
        const T va = value(w.from);
        same[j] &= va == value(static_cast<std::size_t>(first[j]));
        sum[j] += (w.weight * from.m[w.from]) * va;
      }
      for (std::size_t j = 0; j < n_new; ++j) {
        if (mass[j] == 0) continue;
        const T mean_value = same[j] ? value(static_cast<std::size_t>(first[j])) : T(sum[j] / mass[j]);
        if constexpr (std::is_same_v<T, sph::Vec<D>>)
          new_values[j] = lagrangian ? T(to.x[j] - mean_value) : mean_value;
        else
          new_values[j] = mean_value;
      }
    };
    auto mean = [&](const auto& field) {
      using T = typename std::remove_reference_t<decltype(from.*(field.member))>::value_type;
      if constexpr (!std::is_same_v<T, sph::EvaluatedState<D>>) mean_of(field);  // a record, not a state
    };
    (mean(fl), ...);
  }, Set::fields());
  double kinetic_before = 0, kinetic_after = 0;
  for (std::size_t a = 0; a < from.size(); ++a) kinetic_before += 0.5 * from.m[a] * from.v[a].squaredNorm();
  for (std::size_t j = 0; j < n_new; ++j) {
    to.m[j] = mass[j];
    if (mass[j] == 0) continue;
    const auto f = static_cast<std::size_t>(first[j]);
    to.rho[j] = same_rho[j] ? from.rho[f] : mass[j] / volume[j];
    to.e[j] = same_e[j] ? from.e[f] : total_energy[j] / mass[j] - 0.5 * to.v[j].squaredNorm();
    kinetic_after += 0.5 * to.m[j] * to.v[j].squaredNorm();
    if (!to.F.empty()) to.F[j] = std::clamp(to.F[j], 0.0, 1.0);  // a mean of values in [0, 1], to round-off
    if (!to.failed.empty()) to.failed[j] = failed_mass[j] > 0.5 * mass[j];
  }
  report.kinetic_to_heat = kinetic_before - kinetic_after;
  std::vector<std::uint32_t> keep;
  for (std::size_t j = 0; j < n_new; ++j)
    if (to.m[j] > 0) keep.push_back(static_cast<std::uint32_t>(j));
  report.dropped = n_new - keep.size();
  if (report.dropped > 0) {
    to.permute(keep);
    to.resize_storage(keep.size());
    to.n_real = keep.size();
  }
  if (numbered) return;
  to.next_id = std::max(to.next_id, from.next_id);
  for (std::size_t j = 0; j < to.size(); ++j) to.id[j] = to.next_id++;
}

// Sizes the new set's fields as the old set has them (optional ones present where the old
// set has them) around the placed positions, smoothing lengths and materials.
template <int D>
void prepare_new_set(const sph::ParticleSet<D>& from, sph::ParticleSet<D>& to) {
  using Set = sph::ParticleSet<D>;
  if (from.n_ghost() != 0 || to.n_ghost() != 0) throw std::invalid_argument("coupling::transfer: drop the ghosts first");
  const std::size_t n_new = to.size();
  std::apply([&](const auto&... fl) {
    ((fl.optional ? (to.*(fl.member)).assign((from.*(fl.member)).empty() ? 0 : n_new,
                                             sph::zero_value<typename std::remove_reference_t<decltype(to.*(fl.member))>::value_type>())
                  : (to.*(fl.member)).resize(n_new)),
     ...);
  }, Set::fields());
  to.n_real = n_new;
}

// The transfer by overlap: each old particle stands for the cube of its volume m / rho
// around it, each new one for the cube of side cell[j]; an old particle's amounts go to the
// new particles of its material in proportion to the overlap of their cubes (to the
// nearest one of its material where none overlaps). A new particle's mass then matches the
// volume it stands for (equal shares within a leaf gave 1D masses of m and 2 m on one
// lattice in a compressed layer, and a pressure noise that ate the shock).
// `own`: the old particles this rank counts in the report's orphans (the first `own`; the
// rest are other ranks' halo copies, counted there). `numbered`: to's ids are the caller's.
template <int D>
TransferReport transfer_by_overlap(const sph::ParticleSet<D>& from, sph::ParticleSet<D>& to,
                                   const std::vector<double>& cell,
                                   std::size_t own = std::numeric_limits<std::size_t>::max(), bool numbered = false) {
  TransferReport report;
  prepare_new_set(from, to);
  const std::size_t n_new = to.size();
  if (cell.size() != n_new) throw std::invalid_argument("coupling::transfer_by_overlap: one cell size per new particle");
  double H = 0;
  for (double c : cell) H = std::max(H, c);
  auto coord = [H](double x) { return static_cast<long>(std::floor(x / H)); };
  auto key = [](const Eigen::Array<long, D, 1>& c) {
    long k = 0;
    for (int d = 0; d < D; ++d) k = k * 1000003 + c[d];
    return k;
  };
  std::unordered_map<long, std::vector<std::uint32_t>> sites;
  for (std::size_t j = 0; j < n_new; ++j) {
    Eigen::Array<long, D, 1> c;
    for (int d = 0; d < D; ++d) c[d] = coord(to.x[j][d]);
    sites[key(c)].push_back(static_cast<std::uint32_t>(j));
  }
  std::vector<Weight> pairs, mine;
  for (std::size_t a = 0; a < from.size(); ++a) {
    const double half = 0.5 * std::pow(from.m[a] / from.rho[a], 1.0 / D);
    Eigen::Array<long, D, 1> lo, hi, c;
    for (int d = 0; d < D; ++d) {
      lo[d] = coord(from.x[a][d] - half - 0.5 * H);
      hi[d] = coord(from.x[a][d] + half + 0.5 * H);
    }
    mine.clear();
    double sum = 0;
    c = lo;
    for (bool more = true; more;) {
      const auto it = sites.find(key(c));
      if (it != sites.end())
        for (std::uint32_t j : it->second) {
          if (to.material[j] != from.material[a]) continue;
          double overlap = 1;
          for (int d = 0; d < D; ++d)
            overlap *= std::max(0.0, std::min(from.x[a][d] + half, to.x[j][d] + 0.5 * cell[j]) -
                                         std::max(from.x[a][d] - half, to.x[j][d] - 0.5 * cell[j]));
          if (overlap > 0) {
            mine.push_back({static_cast<std::uint32_t>(a), static_cast<std::int64_t>(j), overlap});
            sum += overlap;
          }
        }
      more = false;
      for (int d = 0; d < D; ++d) {  // the next cell of the box, odometer-wise
        if (++c[d] <= hi[d]) {
          more = true;
          break;
        }
        c[d] = lo[d];
      }
    }
    if (sum == 0) {  // the nearest new particle of its material
      report.orphans += a < own;
      double best = std::numeric_limits<double>::infinity();
      std::int64_t j_best = -1;
      for (std::size_t j = 0; j < n_new; ++j)
        if (to.material[j] == from.material[a] && (to.x[j] - from.x[a]).squaredNorm() < best) {
          best = (to.x[j] - from.x[a]).squaredNorm();
          j_best = static_cast<std::int64_t>(j);
        }
      if (j_best < 0) throw std::invalid_argument("coupling::transfer_by_overlap: the new set has no particle of material " +
                                                  std::to_string(from.material[a]));
      mine.push_back({static_cast<std::uint32_t>(a), j_best, 1.0});
      sum = 1.0;
    }
    for (auto& w : mine) pairs.push_back({w.from, w.to, w.weight / sum});
  }
  apply_weights<D>(from, to, pairs, report, numbered);
  return report;
}

}  // namespace ignis::coupling
