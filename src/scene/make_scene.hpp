// The scene a deck names (scene.kind): the flyer on a pellet, or a verification problem.
#pragma once
#include <cmath>
#include <stdexcept>
#include <string>

#include "src/deck/config.hpp"
#include "src/scene/flyer_scene.hpp"
#include "src/scene/gas_scenes.hpp"

namespace ignis {

// `share`: a distributed run's rank builds its share of a flyer scene (the verification
// scenes are small: built whole).
template <int D>
Scene<D> make_scene(const RunConfig& c, const SceneShare& share = {}) {
  const std::string& kind = c.scene.kind;
  if (!is_gas_scene(kind)) return make_flyer_scene<D>(c, share);
  if (kind.rfind("sod", 0) == 0)
    return sod_scene<D>(c.gas.dx, c.gas.layers, c.gas.right_spacing_ratio, c.scene.h_over_dx);
  if constexpr (D == 3) {
    const long n = std::lround(1.0 / c.gas.dx);
    return sedov_scene(static_cast<int>(n), c.gas.octant, c.scene.h_over_dx);
  }
  throw std::invalid_argument("scene.kind = " + kind + " in " + std::to_string(D) + "D");
}

// The particles make_scene places, counted without placing them (`ignis info`, and the
// memory a run needs before it allocates anything).
inline double scene_particles(const RunConfig& c) {
  const std::string& kind = c.scene.kind;
  if (!is_gas_scene(kind)) return flyer_scene_particles(c);
  const int D = c.scene.dimension;
  auto sites = [](double length, double dx) { return std::max(1.0, std::round(length / dx)); };
  if (kind.rfind("sod", 0) == 0) {
    const double width = c.gas.layers * c.gas.dx, dx_r = c.gas.right_spacing_ratio * c.gas.dx;
    return sites(1.0, c.gas.dx) * std::pow(sites(width, c.gas.dx), D - 1) +
           sites(1.0, dx_r) * std::pow(sites(width, dx_r), D - 1);
  }
  const double n = std::round(1.0 / c.gas.dx);
  return std::pow(c.gas.octant ? sites(0.5, 1.0 / n) : n, 3);
}

}  // namespace ignis
