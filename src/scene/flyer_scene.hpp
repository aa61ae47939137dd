// The report's scene: a Kapton flyer of thickness d at v_f onto an explosive pellet at rest.
// x is the flyer's path, with the impact surface at x = 0: the flyer lies at x < 0, the pellet
// in [0, L). In 2D and 3D the flyer is W wide (d x W, or d x W x W), flat or curved, and the
// pellet pellet.width_mm across, both centred on the axis y = 0 (z = 0); a half or quarter
// domain keeps y >= 0 (z >= 0) and mirrors it in the symmetry planes.
#pragma once
#include "src/deck/config.hpp"
#include "src/scene/scene.hpp"

namespace ignis {

// The material indices of the flyer scene's table.
inline constexpr int kFlyerMaterial = 0, kPelletMaterial = 1;

// The flyer scene's material table: the flyer's material, then the pellet's.
MaterialTable flyer_scene_materials(const RunConfig& c);

// The particles make_flyer_scene places, counted without placing them.
double flyer_scene_particles(const RunConfig& c);

template <int D>
Scene<D> make_flyer_scene(const RunConfig& c, const SceneShare& share = {});

}  // namespace ignis
