// Which old particle's cell holds a point: each particle of a set stands for the cube of its
// volume m / rho around it (the transfer's picture, coupling/transfer.hpp). A new lattice
// site takes the material of the particle whose cube holds it, so no site is placed outside
// the material, across a free surface or on the wrong side of an interface.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "particles/particle_set.hpp"

namespace ignis::coupling {

template <int D>
class CellOwner {
 public:
  // Over the particles `members` of p (all real ones when empty).
  explicit CellOwner(const sph::ParticleSet<D>& p, std::vector<std::uint32_t> members = {}) : p_(p) {
    if (members.empty())
      for (std::size_t a = 0; a < p.n_real; ++a) members.push_back(static_cast<std::uint32_t>(a));
    half_.resize(p.n_real, 0.0);
    for (std::uint32_t a : members) {
      half_[a] = 0.5 * std::pow(p.m[a] / p.rho[a], 1.0 / D);
      cell_ = std::max(cell_, 2.0 * half_[a]);
    }
    for (std::uint32_t a : members) cells_[key(p.x[a], Shift::Zero())].push_back(a);
  }

  // The particle whose cube (5 % larger) holds x, the nearest of several; or -1.
  long owner(const sph::Vec<D>& x) const {
    long best_a = -1;
    double best = 1e300;
    constexpr int shifts = D == 1 ? 3 : D == 2 ? 9 : 27;
    for (int m = 0; m < shifts; ++m) {
      Shift s;
      for (int d = 0, r = m; d < D; ++d, r /= 3) s[d] = r % 3 - 1;
      const auto it = cells_.find(key(x, s));
      if (it == cells_.end()) continue;
      for (std::uint32_t a : it->second) {
        const sph::Vec<D> dx = x - p_.x[a];
        // A coarse site lies on the faces of fine cells, and a scene's lattice cell is a box
        // a few per cent off the cube of its volume (its spacing fitted per axis): 5 % of
        // slack leaves no gap between the cubes, the nearest one holding a point they share.
        if (dx.cwiseAbs().maxCoeff() <= half_[a] * 1.05 && dx.squaredNorm() < best) {
          best = dx.squaredNorm();
          best_a = a;
        }
      }
    }
    return best_a;
  }

 private:
  using Shift = Eigen::Array<long, D, 1>;
  // Hashed by cells of the largest cube's side: a cube holding x has its centre in x's
  // cell or a neighbouring one.
  long key(const sph::Vec<D>& x, const Shift& s) const {
    long k = 0;
    for (int d = 0; d < D; ++d) k = k * 1000003 + static_cast<long>(std::floor(x[d] / cell_)) + s[d];
    return k;
  }
  const sph::ParticleSet<D>& p_;
  std::vector<double> half_;
  double cell_ = 0;
  std::unordered_map<long, std::vector<std::uint32_t>> cells_;
};

}  // namespace ignis::coupling
