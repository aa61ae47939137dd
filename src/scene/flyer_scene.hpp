// The report's scene: a Kapton flyer of thickness d at v_f onto an HNS-IV pellet at rest.
// x is the flyer's path, with the impact surface at x = 0: the flyer lies at x < 0, the pellet
// in [0, L). In 2D and 3D the flyer is W wide (d x W, or d x W x W), flat or curved, and the
// pellet pellet.width_mm across, both centred on the axis y = 0 (z = 0); a half or quarter
// domain keeps y >= 0 (z >= 0) and mirrors it in the symmetry planes.
#pragma once
#include "particles/ghosts.hpp"
#include "particles/particle_set.hpp"
#include "particles/strength.hpp"
#include "src/deck/config.hpp"
#include "src/scene/material_model.hpp"

namespace ignis {

template <int D>
struct FlyerScene {
  sph::ParticleSet<D> particles;
  sph::Boundaries<D> boundaries;
  MaterialModel materials;
  double pellet_e0 = 0;  // rest energy of the pellet (kJ/g)
  std::size_t n_flyer = 0, n_pellet = 0;
};

materials::HnsEos make_pellet_eos(const MaterialsConfig& m);

// Kapton's strength (the DuPont fit of src/materials/strength.hpp) as the SPH takes it.
sph::StrengthParams kapton_strength_params();

template <int D>
FlyerScene<D> make_flyer_scene(const RunConfig& c);

}  // namespace ignis
