// The 1D scene of the report: a Kapton flyer of thickness d at v_f onto an HNS-IV pellet at
// rest. The impact surface is x = 0; the flyer occupies [-d, 0), the pellet [0, L).
#pragma once
#include "particles/particle_set.hpp"
#include "src/deck/config.hpp"
#include "src/scene/material_model.hpp"

namespace ignis {

struct FlyerScene {
  sph::ParticleSet<1> particles;
  MaterialModel materials;
  double pellet_e0 = 0;  // rest energy of the pellet (kJ/g)
  std::size_t n_flyer = 0, n_pellet = 0;
};

materials::HnsEos make_pellet_eos(const MaterialsConfig& m);
FlyerScene make_flyer_scene(const RunConfig& c);

}  // namespace ignis
