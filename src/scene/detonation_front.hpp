// Detonation as a Pop-plot experiment sees it: the shock front's trajectory in the pellet,
// and the depth where it reaches the detonation speed and keeps it.
//
// The front is the deepest pellet particle (by its initial depth x0, a Lagrangian
// coordinate) whose pressure is at least `P_front`; in 2D and 3D only particles that started
// within two smoothing lengths of the axis count, so a wave running round the edge of a
// narrow pellet is not the axis's front. The material ahead is at rest, so the front's speed
// in x0 is its speed in the laboratory, the one D_CJ is measured in. The speed at a point of
// the trajectory is its mean since the last point at least `window` of depth behind it; the
// pellet detonates when that speed stays at or above `speed_fraction` D_CJ over `sustain` of
// depth. Where `pressure_fraction` is set, a point where the front carries at least that
// fraction of P_CJ (the largest pressure on the axis within `window` behind it) counts as
// well: a diverging detonation (a narrow flyer's) runs below D_CJ at its full pressure. L_run
// is the depth where the sustained stretch began (the window's centre there), t_det the time
// the front passed it.
//
// A burn that completes behind a stalled front, or a face that burns out at impact while the
// shock dies, never runs at D_CJ: neither is a detonation here (the report's first-F = 1 rule
// counts both; Reaction keeps it selectable).
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "parallel/comm.hpp"
#include "particles/particle_set.hpp"

namespace ignis {

struct FrontCriterion {
  double P_front = 1.0;         // GPa: a particle at or above it is shocked
  double speed_fraction = 0.95; // of D_CJ
  double window = 0.05;         // mm of depth over which the speed is taken
  double sustain = 0.1;         // mm of depth the speed must hold
  double pressure_fraction = 0; // of P_CJ: carried by the front, it counts as detonating (0: speed only)
};

class DetonationFront {
 public:
  DetonationFront(const FrontCriterion& c, double D_CJ, int pellet, double P_CJ = 0)
      : c_(c), D_CJ_(D_CJ), P_CJ_(P_CJ), pellet_(pellet) {}

  // After a step that ended at time t.
  template <int D>
  void observe(const sph::ParticleSet<D>& p, double t, const parallel::Comm& comm = {}) {
    auto on_axis = [&](std::size_t a) {
      if constexpr (D > 1) return p.x0[a].template tail<D - 1>().norm() <= 2.0 * p.h[a];
      return true;
    };
    double X = front_;
    for (std::size_t a = 0; a < p.n_real; ++a)
      if (p.material[a] == pellet_ && p.P[a] >= c_.P_front && p.x0[a][0] > X && on_axis(a)) X = p.x0[a][0];
    X = comm.max(X);  // the deepest over all ranks
    if (X <= front_) return;
    double P = 0;  // the front's pressure
    if (c_.pressure_fraction > 0) {
      for (std::size_t a = 0; a < p.n_real; ++a)
        if (p.material[a] == pellet_ && p.x0[a][0] > X - c_.window && p.x0[a][0] <= X && on_axis(a))
          P = std::max(P, p.P[a]);
      P = comm.max(P);
    }
    advance_to(X, t, P);
  }

  bool detonated() const { return detonated_; }
  double L_run() const { return L_run_; }  // mm
  double t_det() const { return t_det_; }  // us
  double D_CJ() const { return D_CJ_; }
  // The front's depth and its last speed over the window (0 before the window is covered).
  double front() const { return front_; }
  double speed() const { return speed_; }
  struct Point {
    double t, X, P;  // P: the front's pressure (0 where the pressure rule is off)
    template <class A>
    void archive(A& a) { a & t & X & P; }
  };
  const std::vector<Point>& trajectory() const { return trajectory_; }

  // What the front has seen so far (a checkpoint).
  template <class A>
  void archive(A& a) {
    a & trajectory_ & front_ & speed_ & fast_ & fast_since_ & fast_since_t_ & detonated_ & L_run_ & t_det_;
  }

 private:
  void advance_to(double X, double t, double P) {
    front_ = X;
    trajectory_.push_back({t, X, P});
    if (detonated_) return;
    // The latest point at least a window behind the front (the front advances by a
    // particle spacing at a time, which need not divide the window).
    auto first = std::upper_bound(trajectory_.begin(), trajectory_.end(), X - c_.window,
                                  [](double x, const Point& q) { return x < q.X; });
    if (first == trajectory_.begin()) {  // the window is not covered yet
      speed_ = 0;
      return;
    }
    --first;
    if (t <= first->t) {
      speed_ = 0;
      return;
    }
    speed_ = (X - first->X) / (t - first->t);
    const bool full_pressure = c_.pressure_fraction > 0 && P >= c_.pressure_fraction * P_CJ_;
    if (speed_ < c_.speed_fraction * D_CJ_ && !full_pressure) {
      fast_ = false;
      return;
    }
    if (!fast_) {
      fast_ = true;
      fast_since_ = X - 0.5 * c_.window;
      fast_since_t_ = 0.5 * (t + first->t);
    }
    if (X - 0.5 * c_.window - fast_since_ >= c_.sustain) {
      detonated_ = true;
      L_run_ = fast_since_;
      t_det_ = fast_since_t_;
    }
  }

  FrontCriterion c_;
  double D_CJ_, P_CJ_;
  int pellet_;
  std::vector<Point> trajectory_;
  double front_ = -1e300, speed_ = 0;
  bool fast_ = false;  // the speed has held since depth fast_since_ (time fast_since_t_)
  double fast_since_ = 0, fast_since_t_ = 0;
  bool detonated_ = false;
  double L_run_ = 0, t_det_ = 0;
};

}  // namespace ignis
