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
#include <string>
#include <vector>

#include "particles/particle_set.hpp"

namespace ignis::diagnostics {

class Gauges {
 public:
  Gauges(std::vector<double> depths_mm, double interval_us, bool follow_material,
         int pellet_material);

  // Called once at the initial state and after every step (ghosts included, so a gauge on a
  // symmetry plane sees both sides).
  template <int D>
  void sample(const sph::ParticleSet<D>& p, double t);

  const std::vector<double>& times() const { return t_; }
  const std::vector<std::vector<double>>& pressures() const { return P_; }
  const std::vector<std::vector<double>>& burn_fractions() const { return F_; }
  // Per sample k: the largest pressure read in (t_{k-1}, t_k] (the first: at t_0).
  const std::vector<std::vector<double>>& pressure_maxima() const { return P_max_; }
  std::string csv() const;    // header t_us,P_<depth>mm,...
  std::string csv_max() const;  // the maxima, same header
  std::string csv_F() const;  // header t_us,F_<depth>mm,... (empty table without reaction)

 private:
  struct Reading {
    double P, v, F;
  };
  template <int D>
  Reading read(const sph::ParticleSet<D>& p, double x) const;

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
