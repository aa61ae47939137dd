// summary.json of DESIGN.md's run directory, composed from the figures a run gathered.
#pragma once
#include <optional>
#include <string>

#include "src/deck/deck.hpp"
#include "src/io/json.hpp"

namespace ignis::io {

// The deck echoed as nested objects, every key with its value (defaults filled).
Json deck_echo(const deck::Deck& d);

// The closest approach of two particles over the run, over the initial spacing.
struct PairingFigure {
  double min_over_dx = 0, t_us = 0;
  std::string particle;  // the particle, its position and material
  template <class A>
  void archive(A& a) { a & min_over_dx & t_us & particle; }
};

struct ReactionFigures {
  double max_F = 0;
  bool detonated = false;  // by `rule`
  double L_run_mm = 0, t_det_us = 0, f_d = 0;
  std::string rule;
  // Each rule's outcome (src/scene/detonation_front.hpp, reaction.hpp).
  struct Outcome {
    bool detonated = false;
    double L_run_mm = 0, t_det_us = 0;
  };
  Outcome front, first_burnt;
  double front_depth_mm = 0, front_speed = 0;  // the front where the run ended, its last speed
  double D_CJ = 0, P_CJ = 0, e0 = 0;  // the CJ state from the pellet's rest energy e0
  double F0max = 0;
  long substeps_limit = 0, substeps_max = 0;
  double substeps_mean = 0, substeps_mean_of_step_max = 0;
};

struct RunFigures {
  double wall_s = 0;
  long steps = 0;
  double t_end_us = 0;
  std::size_t particles = 0, particles_initial = 0, particles_max = 0;
  double particles_mean = 0;
  double particle_steps = 0;  // the particle count summed over the steps
  int dimension = 1, threads = 1;
  double neighbours_mean = 0;
  double rest_skipped = 0;  // the fraction of particle-evaluations skipped (rest_region.hpp)
  // Conservation drift: mass relative to itself, momentum to the flyer's, energy to the
  // kinetic energy brought in.
  double drift_mass = 0, drift_momentum = 0, drift_energy = 0;
  // 2D/3D: over every particle, over the intact ones, and at the end the closest pair over
  // dx and the particles nearer than 0.2 dx (pairs that persist).
  PairingFigure pairing, pairing_intact;
  double end_closest_over_dx = 0;
  long end_close_particles = 0;
  const ReactionFigures* reaction = nullptr;  // null: an inert run
  std::optional<Json> domain;  // the open boundaries' ledger (src/driver/moving_domain.hpp)
  std::optional<Json> parallel;  // a distributed run's ranks and decomposition (parallel/)
  std::string exit = "ok";
};

Json summary_json(const deck::Deck& deck, const RunFigures& f);

}  // namespace ignis::io
