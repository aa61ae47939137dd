// A box [lo, hi) filled with a lattice of about spacing dx: centres half a spacing in from
// the faces, the spacing per axis adjusted so that a whole number of cells fits.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "particles/particle_set.hpp"

namespace ignis::sph {

template <int D>
struct Lattice {
  std::vector<Vec<D>> x;
  double cell_volume = 0;  // the volume (area, length) each site stands for
};

// The number of sites lattice(lo, hi, dx) places, without placing them (as a double: a
// deck's resolution may ask for more than any integer type holds).
template <int D>
double lattice_count(const Vec<D>& lo, const Vec<D>& hi, double dx) {
  double total = 1;
  for (int k = 0; k < D; ++k) total *= std::max(1.0, std::round((hi[k] - lo[k]) / dx));
  return total;
}

template <int D>
Lattice<D> lattice(const Vec<D>& lo, const Vec<D>& hi, double dx) {
  Eigen::Array<long, D, 1> n;
  Vec<D> step;
  Lattice<D> l;
  l.cell_volume = 1;
  long total = 1;
  for (int k = 0; k < D; ++k) {
    n[k] = std::max(1L, std::lround((hi[k] - lo[k]) / dx));
    step[k] = (hi[k] - lo[k]) / static_cast<double>(n[k]);
    l.cell_volume *= step[k];
    total *= n[k];
  }
  l.x.resize(static_cast<std::size_t>(total));
  for (long q = 0; q < total; ++q) {
    long rest = q;
    for (int k = 0; k < D; ++k) {
      l.x[q][k] = lo[k] + (static_cast<double>(rest % n[k]) + 0.5) * step[k];
      rest /= n[k];
    }
  }
  return l;
}

}  // namespace ignis::sph
