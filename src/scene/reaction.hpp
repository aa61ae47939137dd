// The Ignition & Growth burn of the pellet's particles after each hydro step, and what the
// report measures of it: max F, detonation, run distance, time to detonation, f_d (Eq. 5.1).
//
// Detonation (the report's Eq. 5.1 does not define it further), by the deck's rule:
// - front (default): the shock front on the axis reaches the detonation speed and keeps it
//   (detonation_front.hpp); L_run is the depth where it did, as a Pop plot measures it;
// - first_burnt (the report's reading): the first time any pellet particle burns completely
//   (F = 1; the burn integrator ends a step exactly at 1); L_run is that particle's initial
//   depth below the impact surface (x0), t_det the time.
// Both are followed in every run; f_d = max F - 1 without detonation, L0 / L_run with it,
// by the chosen rule.
#pragma once
#include <vector>

#include "parallel/comm.hpp"
#include "particles/halo.hpp"
#include "particles/neighbours.hpp"
#include "particles/particle_set.hpp"
#include "src/deck/config.hpp"
#include "src/materials/detonation.hpp"
#include "src/materials/ignition_growth.hpp"
#include "src/scene/detonation_front.hpp"
#include "src/scene/material_table.hpp"

namespace ignis {

struct SubstepStats {
  long max = 0;                  // most sub-steps of one particle in one step, over the run
  double sum = 0, count = 0;     // over reacting particle-steps: the mean is sum/count
  double step_max_sum = 0;       // sum over steps of each step's max (for its mean)
  long steps = 0;
  double mean() const { return count > 0 ? sum / count : 0.0; }
  double mean_step_max() const { return steps > 0 ? step_max_sum / steps : 0.0; }
  template <class A>
  void archive(A& a) { a & max & sum & count & step_max_sum & steps; }
};

class Reaction {
 public:
  // Burns the particles of `material`, an explosive of the table with a reaction rate, at
  // rest with specific energy `rest_energy` (which sets its CJ state).
  Reaction(const ReactionConfig& cfg, const Material& explosive, int material,
           double rest_energy);

  // Burns every real pellet particle over dt at its post-step (rho, e); updates F and P.
  // `neighbours` (the step's last lists) are used only by the optional smoothing.
  // In a distributed run the figures are reduced over `comm`'s ranks, and the smoothing
  // sees the other ranks' burnt F through `halo`.
  template <int D>
  void burn(sph::ParticleSet<D>& p, const sph::NeighbourList& neighbours, double dt,
            double t_end_of_step, const parallel::Comm& comm = {}, sph::Halo<D>* halo = nullptr);

  double max_F() const { return max_F_; }
  // By the deck's rule.
  bool detonated() const;
  double L_run() const;  // mm; meaningful when detonated
  double t_det() const;  // us
  double f_d() const;
  // By each rule.
  struct FirstBurnt {
    bool detonated = false;
    double L_run = 0, t_det = 0;
    template <class A>
    void archive(A& a) { a & detonated & L_run & t_det; }
  };
  const FirstBurnt& first_burnt() const { return first_burnt_; }
  const DetonationFront& front() const { return front_; }
  const materials::CjState& cj() const { return cj_; }
  double rest_energy() const { return rest_energy_; }  // kJ/g, the pellet's at t = 0
  DetonationRule rule() const { return cfg_.detonation; }
  double F0max() const { return ig_.F0max; }
  const SubstepStats& substeps() const { return stats_; }
  long last_step_max() const { return last_step_max_; }

  // The burn's history (a checkpoint); the rest is the deck's.
  template <class A>
  void archive(A& a) { a & max_F_ & first_burnt_ & front_ & stats_ & last_step_max_; }

 private:
  template <int D>
  void smooth(sph::ParticleSet<D>& p, const sph::NeighbourList& neighbours,
              const std::vector<double>& F_old);

  materials::IgnitionGrowth ig_;
  materials::HnsEos eos_;
  ReactionConfig cfg_;
  int pellet_;
  double rest_energy_;
  materials::CjState cj_;
  double max_F_ = 0;
  FirstBurnt first_burnt_;
  DetonationFront front_;
  SubstepStats stats_;
  long last_step_max_ = 0;
  std::vector<double> F_old_, w_sum_, F_sum_;
};

}  // namespace ignis
