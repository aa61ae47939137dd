// The stage of a deck's resolution.mode on a simulation (ignis run and the tests build runs
// alike through it).
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "src/deck/config.hpp"
#include "src/driver/adaptive_stage.hpp"
#include "src/driver/regularisation_stage.hpp"
#include "src/driver/simulation.hpp"

namespace ignis {

// The stage of the deck's resolution.mode (none for standard SPH: nothing of the grid is
// built), made from the scene at t = 0 (its materials' initial states).
// Returns the adaptive stage (its forest goes into the snapshots), or null.
template <int D>
AdaptiveRegularisation<D>* add_resolution_stage(Simulation<D>& sim, const RunConfig& cfg,
                                                std::function<void(const std::string&)> log) {
  using R = RunConfig::Resolution;
  if (cfg.resolution == R::standard) return nullptr;
  if (cfg.resolution == R::uniform) {
    sim.add_stage(std::make_unique<UniformRegularisation<D>>(cfg.regularise_every, cfg.scene.dx,
                                                             cfg.scene.h_over_dx, std::move(log)));
    return nullptr;
  }
  coupling::AdaptSettings a;
  a.fine_spacing = cfg.scene.dx;
  a.levels = cfg.levels;
  a.h_over_dx = cfg.scene.h_over_dx;
  a.per_leaf = static_cast<int>(std::ceil(2.0 * cfg.scene.h_over_dx - 1e-9));
  a.quiet_pressure = cfg.quiet_pressure;
  a.explosive = sim.scene().reactive_material;
  a.F_low = cfg.burn_low;
  a.shock_indicator = cfg.shock_indicator;
  a.lead_factor = cfg.lead_factor;
  a.burn_gradient = cfg.burn_gradient;
  a.coarsen_burnt = cfg.coarsen_burnt;
  a.F_high = cfg.burn_high;
  const Zoning z = cfg.resolution == R::zoned ? Zoning::zoned : cfg.resolution == R::grid ? Zoning::grid : Zoning::ahead;
  auto stage = std::make_unique<AdaptiveRegularisation<D>>(z, cfg.regularise_every, cfg.cfl, a,
                                                          coupling::pristine_state_of(sim.particles(), sim.comm()), std::move(log));
  stage->zone_half_width = cfg.scene.width;
  auto* raw = stage.get();
  sim.add_stage(std::move(stage));
  return raw;
}

}  // namespace ignis
