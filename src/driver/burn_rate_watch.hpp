// The total burn rate d(sum m F)/dt across a regularisation (issue 12's artefact metric: a
// remap that moves the shock's state off its Hugoniot shows as a jump in it). Sampled before
// every step while a stage regularises; the rate of the step before a regularisation and of
// the step after it are logged as
//   burn rate across the regularisation at step N: before R1, after R2 (1/us)
// with, for scale, the mean step-to-step change of the rate since the last one.
#pragma once
#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <string>

#include "src/driver/simulation.hpp"

namespace ignis {

template <int D>
class BurnRateWatch {
 public:
  // Before each step, before any regularisation of it.
  void sample(const Simulation<D>& sim, const std::function<void(const std::string&)>& log) {
    const auto& p = sim.particles();
    if (!sim.reaction()) return;  // every rank alike (one without particles has no F)
    double burnt = 0, mass = 0;
    for (std::size_t a = 0; a < p.n_real; ++a) {
      burnt += p.m[a] * p.F[a];
      if (p.material[a] == sim.scene().reactive_material) mass += p.m[a];
    }
    burnt = sim.comm().sum(burnt);
    mass = sim.comm().sum(mass);
    const double t = sim.time();
    if (t > t_prev_) {
      const double rate = (burnt - burnt_prev_) / mass / (t - t_prev_);
      if (pending_ >= 0) {
        log(fmt::format("burn rate across the regularisation at step {}: before {:.6e}, after {:.6e} "
                        "(1/us; the mean step-to-step change before it {:.3e})",
                        pending_, before_, rate, changes_ > 0 ? change_sum_ / changes_ : 0.0));
        pending_ = -1;
        change_sum_ = 0;
        changes_ = 0;
      } else if (have_rate_) {
        change_sum_ += std::abs(rate - rate_);
        ++changes_;
      }
      rate_ = rate;
      have_rate_ = true;
    }
    burnt_prev_ = burnt;
    t_prev_ = t;
  }
  // This step regularises: the rate of the step before it is the "before".
  void regularising(long step) {
    if (!have_rate_) return;
    pending_ = step;
    before_ = rate_;
    have_rate_ = false;  // the step after is compared with it, not counted as noise
  }

  template <class A>
  void archive(A& a) {
    a & burnt_prev_ & t_prev_ & rate_ & before_ & change_sum_ & changes_ & pending_ & have_rate_;
  }

 private:
  double burnt_prev_ = 0, t_prev_ = -1, rate_ = 0, before_ = 0, change_sum_ = 0;
  long changes_ = 0, pending_ = -1;
  bool have_rate_ = false;
};

}  // namespace ignis
