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

// Calls f(x, cell_volume) for each site of the lattice, in its order, without storing them
// (a distributed run's rank keeps only its share of a body).
template <int D, class F>
void for_each_site(const Vec<D>& lo, const Vec<D>& hi, double dx, F&& f) {
  Eigen::Array<long, D, 1> n;
  Vec<D> step;
  double cell_volume = 1;
  long total = 1;
  for (int k = 0; k < D; ++k) {
    n[k] = std::max(1L, std::lround((hi[k] - lo[k]) / dx));
    step[k] = (hi[k] - lo[k]) / static_cast<double>(n[k]);
    cell_volume *= step[k];
    total *= n[k];
  }
  Vec<D> x;
  for (long q = 0; q < total; ++q) {
    long rest = q;
    for (int k = 0; k < D; ++k) {
      x[k] = lo[k] + (static_cast<double>(rest % n[k]) + 0.5) * step[k];
      rest /= n[k];
    }
    f(x, cell_volume);
  }
}

template <int D>
Lattice<D> lattice(const Vec<D>& lo, const Vec<D>& hi, double dx) {
  Lattice<D> l;
  l.x.reserve(static_cast<std::size_t>(lattice_count<D>(lo, hi, dx)));
  for_each_site<D>(lo, hi, dx, [&l](const Vec<D>& x, double volume) {
    l.x.push_back(x);
    l.cell_volume = volume;
  });
  return l;
}

}  // namespace ignis::sph
