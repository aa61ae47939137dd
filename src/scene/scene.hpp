// What every scene hands the simulation: the particles in their initial state, the boundary
// conditions, the material table, and what the diagnostics need to know of the scene.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "particles/ghosts.hpp"
#include "particles/particle_set.hpp"
#include "src/scene/material_table.hpp"

namespace ignis {

template <int D>
struct Scene {
  sph::ParticleSet<D> particles;
  sph::Boundaries<D> boundaries;
  MaterialTable materials;
  double spacing = 0;         // the initial particle spacing (the unit of pairing figures)
  int gauge_material = -1;    // the material gauges read (the pellet); -1: every material
  int reactive_material = -1; // the explosive that burns when the deck enables the reaction
  // The bodies by name and particle count, and facts of the set-up, for logs and `info`.
  std::vector<std::pair<std::string, std::size_t>> bodies;
  std::vector<std::string> facts;
  // False when this process holds only its share of the particles (SceneShare): the counts
  // in `bodies` are still the whole scene's.
  bool whole = true;
};

// A distributed run's ranks build their shares of a scene: every `ranks`-th particle in the
// placing order from `rank` on, so that no rank holds the whole scene. A particle's id is
// its place in that order on any number of ranks.
struct SceneShare {
  long rank = 0, ranks = 1;
  bool keeps(std::uint64_t place) const { return static_cast<long>(place % static_cast<std::uint64_t>(ranks)) == rank; }
};

}  // namespace ignis
