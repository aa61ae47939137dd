// The transfer of a particle set's state onto a new particle set through the grid's leaves
// (issue 12's regularisation): each old particle's amounts go to the new particles of its
// material in its leaf, in equal shares (to the new particles of its material in the
// leaf nearest to it where its own leaf has none of them). Every weight is non-negative and
// each old particle's weights sum to one, so:
// - mass (per material), momentum, total energy and reacted mass m F are conserved to
//   round-off;
// - every intensive field (the registry's Transfer::intensive: v, F, S, eps_p, alpha, ...)
//   is a mass-weighted mean of old values, so F stays in [0, 1] and a convex yield surface
//   holds the mean of stresses inside it (the caller returns S to its material's own
//   surface, whose hardening may differ: particles/strength.hpp's radial_return);
// - the density is the new mass over its share of the old volume m / rho;
// - the kinetic energy the averaging of velocities removes becomes heat in e (reported).
// New particles get new ids; the caller's `to` holds their positions, smoothing lengths and
// materials (the registry's Transfer::placed and the material label). A new particle that
// receives no mass (its leaf holds none of its material) is removed.
#pragma once
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "grid/binning.hpp"
#include "grid/forest.hpp"
#include "particles/particle_set.hpp"

namespace ignis::coupling {

struct TransferReport {
  double kinetic_to_heat = 0;  // the kinetic energy turned into heat (mass x velocity^2)
  std::size_t orphans = 0;     // old particles whose leaf held no new particle of their material
  std::size_t dropped = 0;     // new particles removed for want of mass
};

template <int D>
std::vector<std::array<double, D>> points_of(const sph::ParticleSet<D>& p) {
  std::vector<std::array<double, D>> x(p.n_real);
  for (std::size_t a = 0; a < p.n_real; ++a)
    for (int k = 0; k < D; ++k) x[a][k] = p.x[a][k];
  return x;
}

template <int D>
TransferReport transfer(const grid::Forest<D>& f, const sph::ParticleSet<D>& from, sph::ParticleSet<D>& to) {
  using Set = sph::ParticleSet<D>;
  TransferReport report;
  if (from.n_ghost() != 0 || to.n_ghost() != 0) throw std::invalid_argument("coupling::transfer: drop the ghosts first");
  const std::size_t n_new = to.size();
  // Optional fields follow the old set: present in the new one where present in the old.
  std::apply([&](const auto&... fl) {
    ((fl.optional ? (to.*(fl.member)).assign((from.*(fl.member)).empty() ? 0 : n_new,
                                             sph::zero_value<typename std::remove_reference_t<decltype(to.*(fl.member))>::value_type>())
                  : (to.*(fl.member)).resize(n_new)),
     ...);
  }, Set::fields());
  to.n_real = n_new;
  const grid::Bins old_bins = grid::bin_points<D>(f, points_of(from));
  const grid::Bins new_bins = grid::bin_points<D>(f, points_of(to));

  // A group: the new particles of one material in one leaf.
  std::vector<std::int64_t> group_of(n_new);
  std::vector<std::vector<std::uint32_t>> members;
  std::vector<int> group_material;
  std::vector<std::int64_t> leaf_first_group(f.size() + 1, 0);
  for (std::size_t k = 0; k < f.size(); ++k) {
    leaf_first_group[k] = static_cast<std::int64_t>(members.size());
    for (std::uint32_t i = new_bins.start[k]; i < new_bins.start[k + 1]; ++i) {
      const std::uint32_t j = new_bins.order[i];
      std::int64_t g = -1;
      for (std::size_t q = static_cast<std::size_t>(leaf_first_group[k]); q < members.size(); ++q)
        if (group_material[q] == to.material[j]) g = static_cast<std::int64_t>(q);
      if (g < 0) {
        g = static_cast<std::int64_t>(members.size());
        members.emplace_back();
        group_material.push_back(to.material[j]);
      }
      members[static_cast<std::size_t>(g)].push_back(j);
      group_of[j] = g;
    }
  }
  leaf_first_group[f.size()] = static_cast<std::int64_t>(members.size());
  auto group_in_leaf = [&](std::size_t k, int material) -> std::int64_t {
    for (auto g = leaf_first_group[k]; g < leaf_first_group[k + 1]; ++g)
      if (group_material[static_cast<std::size_t>(g)] == material) return g;
    return -1;
  };
  // The group each old particle gives to.
  std::vector<std::int64_t> target(from.size());
  for (std::size_t a = 0; a < from.size(); ++a) {
    std::int64_t g = group_in_leaf(old_bins.leaf[a], from.material[a]);
    if (g < 0) {  // the nearest new particle of its material
      ++report.orphans;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < n_new; ++j)
        if (to.material[j] == from.material[a] && (to.x[j] - from.x[a]).squaredNorm() < best) {
          best = (to.x[j] - from.x[a]).squaredNorm();
          g = group_of[j];
        }
      if (g < 0) throw std::invalid_argument("coupling::transfer: the new set has no particle of material " +
                                             std::to_string(from.material[a]));
    }
    target[a] = g;
  }

  const std::size_t groups = members.size();
  std::vector<double> mass(groups, 0.0), volume(groups, 0.0), total_energy(groups, 0.0), failed_mass(groups, 0.0);
  for (std::size_t a = 0; a < from.size(); ++a) {
    const auto g = static_cast<std::size_t>(target[a]);
    mass[g] += from.m[a];
    volume[g] += from.m[a] / from.rho[a];
    total_energy[g] += from.m[a] * (from.e[a] + 0.5 * from.v[a].squaredNorm());
    if (!from.failed.empty() && from.failed[a]) failed_mass[g] += from.m[a];
  }
  // Every intensive field: the group's mass-weighted mean, given to each member.
  std::apply([&](const auto&... fl) {
    auto mean = [&](const auto& field) {
      if (field.transfer != sph::Transfer::intensive) return;
      const auto& old_values = from.*(field.member);
      auto& new_values = to.*(field.member);
      if (old_values.empty()) return;
      using T = typename std::remove_reference_t<decltype(old_values)>::value_type;
      std::vector<T> sum(groups, sph::zero_value<T>());
      for (std::size_t a = 0; a < from.size(); ++a) sum[static_cast<std::size_t>(target[a])] += from.m[a] * old_values[a];
      for (std::size_t j = 0; j < n_new; ++j) {
        const auto g = static_cast<std::size_t>(group_of[j]);
        if (mass[g] > 0) new_values[j] = sum[g] / mass[g];
      }
    };
    (mean(fl), ...);
  }, Set::fields());
  double kinetic_before = 0, kinetic_after = 0;
  for (std::size_t a = 0; a < from.size(); ++a) kinetic_before += 0.5 * from.m[a] * from.v[a].squaredNorm();
  for (std::size_t j = 0; j < n_new; ++j) {
    const auto g = static_cast<std::size_t>(group_of[j]);
    const double share = 1.0 / static_cast<double>(members[g].size());
    to.m[j] = mass[g] * share;
    if (to.m[j] == 0) continue;
    to.rho[j] = mass[g] / volume[g];
    to.e[j] = total_energy[g] / mass[g] - 0.5 * to.v[j].squaredNorm();
    kinetic_after += 0.5 * to.m[j] * to.v[j].squaredNorm();
    if (!to.F.empty()) to.F[j] = std::clamp(to.F[j], 0.0, 1.0);  // a mean of values in [0, 1], to round-off
    if (!to.failed.empty()) to.failed[j] = failed_mass[g] > 0.5 * mass[g];
  }
  report.kinetic_to_heat = kinetic_before - kinetic_after;
  // New particles without mass go; the rest take new ids.
  std::vector<std::uint32_t> keep;
  for (std::size_t j = 0; j < n_new; ++j)
    if (to.m[j] > 0) keep.push_back(static_cast<std::uint32_t>(j));
  report.dropped = n_new - keep.size();
  if (report.dropped > 0) {
    to.permute(keep);
    to.resize_storage(keep.size());
    to.n_real = keep.size();
  }
  to.next_id = std::max(to.next_id, from.next_id);
  for (std::size_t j = 0; j < to.size(); ++j) to.id[j] = to.next_id++;
  return report;
}

}  // namespace ignis::coupling
