// Virtual pressure gauges in the pellet, sampled at fixed times.
//
// A gauge follows the material by default (it is advected with the interpolated velocity
// from its initial depth), as an embedded manganin or PVDF gauge does; `space` keeps it at
// a fixed position. Values are Shepard interpolants (Eq. 2.5) over pellet particles only,
// and each sample time is linearly interpolated between the two steps around it. Beside each
// sample the gauge keeps the largest pressure it read since the sample before (at every
// step and at both samples): a spike shorter than the interval shows in the maximum even
// where the samples miss it. In 2D and 3D the gauges sit on the flyer's axis (y = z = 0) at
// their depths.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "parallel/comm.hpp"
#include "particles/particle_set.hpp"

namespace ignis::diagnostics {

class Gauges {
 public:
  Gauges(std::vector<double> depths_mm, double interval_us, bool follow_material,
         int pellet_material);

  // Called once at the initial state and after every step (ghosts included, so a gauge on a
  // symmetry plane sees both sides). In a distributed run every rank calls it: the sums are
  // taken over each rank's own particles and their images (not the halo, which other ranks
  // count) and added over `comm`'s ranks, so all of them hold the same tables.
  template <int D>
  void sample(const sph::ParticleSet<D>& p, double t, const parallel::Comm& comm = {});

  const std::vector<double>& times() const { return t_; }
  const std::vector<std::vector<double>>& pressures() const { return P_; }
  const std::vector<std::vector<double>>& burn_fractions() const { return F_; }
  // Per sample k: the largest pressure read in (t_{k-1}, t_k] (the first: at t_0).
  const std::vector<std::vector<double>>& pressure_maxima() const { return P_max_; }
  // The tables as CSV: a header line, then the samples from row `from` on.
  enum class Table { pressure, pressure_max, burn_fraction };
  std::string csv_header(Table t) const;  // t_us,P_<depth>mm,... (F_<depth>mm for the burn)
  std::string csv_rows(Table t, std::size_t from = 0) const;
  std::string csv(Table t = Table::pressure) const { return csv_header(t) + csv_rows(t); }
  std::size_t rows() const { return t_.size(); }

  // The state between samples and the samples so far (a checkpoint).
  template <class A>
  void archive(A& a) {
    a & x_ & t_prev_ & next_ & prev_ & t_ & P_ & F_ & P_max_ & running_max_;
  }

 private:
  struct Reading {
    double P, v, F;
    template <class A>
    void archive(A& a) { a & P & v & F; }
  };
  // The kernel-weighted sums w, wP, wv, wF of one gauge.
  template <int D>
  std::array<double, 4> sums(const sph::ParticleSet<D>& p, double x) const;

  std::vector<double> depth_, x_;  // initial depth, current position (mm)
  double interval_;
  bool follow_;
  int pellet_;
  double t_prev_ = -1, next_ = 0;
  std::vector<Reading> prev_;
  std::vector<double> t_;
  std::vector<std::vector<double>> P_, F_, P_max_;
  std::vector<double> running_max_;  // since the last sample
};

}  // namespace ignis::diagnostics
