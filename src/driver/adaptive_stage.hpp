// The stage of adaptive resolution (coupling/adaptive.hpp): before the first step and every
// N steps after it, the forest is built over the particles, fine in the bands and coarse
// elsewhere, and the particles are re-zoned on it. Three of section 6.1.1's modes:
//   zoned (c): once, before the first step, a fine zone twice the flyer's width across,
//              coarser outside; never again (variable-mass zoning);
//   grid  (d): every N steps, every particle remapped with the smoothing length the PETSc
//              h field gives per leaf (the report's regularisation);
//   ahead (e): every N steps, only pristine material ahead of the shock refined and quiet
//              material coarsened; no shocked or burning particle is remapped.
// The forest is built anew from the particles at each regularisation; a checkpoint keeps
// only the last one's leaves (for the snapshots) and the burn-rate record. In a distributed
// run every rank builds the same forest and re-zones its own share on it
// (coupling::Sharing); mode grid's h field is solved over the same ranks.
#pragma once
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "coupling/adaptive.hpp"
#include "coupling/h_field.hpp"
#include "particles/rates.hpp"
#include "particles/strength.hpp"
#include "src/driver/burn_rate_watch.hpp"
#include "src/driver/simulation.hpp"
#include "src/driver/step_clock.hpp"
#include "src/io/snapshot.hpp"

namespace ignis {
namespace grid {
// A leaf in a checkpoint (the stage keeps the last regularisation's for the snapshots).
template <int D>
void archive(io::Archive& a, Leaf<D>& l) {
  a & l.level & l.size;
  for (auto& x : l.lo) a & x;
}
}  // namespace grid

enum class Zoning { zoned, grid, ahead };

template <int D>
struct AdaptiveRegularisation : Stage<D> {
  Zoning zoning;
  long every;  // steps between regularisations (zoned: unused)
  double cfl;
  coupling::AdaptSettings settings;
  coupling::PristineState pristine;
  double zone_half_width = 0;  // zoned: the fine zone's half width across the flight axis
  std::function<void(const std::string&)> log;
  // The last regularisation's leaves and their band flags and h (for snapshots).
  std::vector<grid::Leaf<D>> leaves;
  std::vector<std::uint8_t> band;
  std::vector<double> leaf_h;
  BurnRateWatch<D> burn_rate;
  StepClock clock;

  AdaptiveRegularisation(Zoning z, long n, double c, const coupling::AdaptSettings& s,
                         coupling::PristineState ps, std::function<void(const std::string&)> l)
      : zoning(z), every(n), cfl(c), settings(s), pristine(std::move(ps)), log(std::move(l)) {
    settings.remap_all = z != Zoning::ahead;
  }

  // Zoned before the first evaluation (the first snapshot shows it), then every N steps.
  bool due(long step) const { return step > 0 && zoning != Zoning::zoned && every > 0 && step % every == 0; }

  void at_start(Simulation<D>& sim) override { regularise(sim, false); }

  void archive(io::Archive& a) override { a & leaves & band & leaf_h & burn_rate; }

  void before_step(Simulation<D>& sim) override {
    burn_rate.sample(sim, log);
    clock.tick(due(sim.steps()));
    if (!due(sim.steps())) return;
    burn_rate.regularising(sim.steps());
    regularise(sim, true);
  }

  void regularise(Simulation<D>& sim, bool evaluate) {
    const auto t0 = std::chrono::steady_clock::now();
    auto& p = sim.particles();
    const coupling::Classified<D> c =
        coupling::classify(p, pristine, settings,
                           settings.burn_gradient > 0 ? coupling::burn_steepness(p, sim.work().neighbours)
                                                      : std::vector<double>{});
    const coupling::SeedBand<D> seeds = seed_band(sim, c);
    const double lead = seeds.lead();
    using Parts = typename coupling::SeedBand<D>::Parts;
    std::function<Parts(const grid::Leaf<D>&)> parts = [&](const grid::Leaf<D>& leaf) { return seeds.parts(leaf); };
    if (zoning == Zoning::zoned)
      parts = [this](const grid::Leaf<D>& leaf) {
        for (int d = 1; d < D; ++d)
          if (leaf.lo[d] + leaf.size <= -zone_half_width || leaf.lo[d] >= zone_half_width) return Parts{};
        return Parts{true, false, false};  // in the zone: "within reach"
      };
    const std::function<bool(const Parts&)> in_band = coupling::SeedBand<D>::in_band;
    const parallel::Comm& comm = sim.comm();
    const grid::Forest<D> forest = coupling::forest_over<D, 3>(p, settings, parts, in_band, comm);
    // Each leaf's particles contiguous from now on, until the next regularisation renews
    // the forest. A 1D forest's curve is the order of x, which the bounding cube's curve is
    // too, without clamping the particles that leave the brick; mode zoned's one forest
    // would stand for the whole run while the particles leave it.
    if (D > 1 && zoning != Zoning::zoned) sim.sort_along(coupling::curve_frame_of(forest));
    leaves = forest.leaves();
    const std::vector<int> banded = coupling::band_flags<D, 3>(forest, parts, in_band, comm);
    band.assign(banded.begin(), banded.end());
    std::vector<double> spacing;
    if (zoning == Zoning::grid) spacing = h_field_spacing(forest, comm);
    leaf_h.resize(forest.size());
    for (std::size_t k = 0; k < forest.size(); ++k)
      leaf_h[k] = settings.h_over_dx * (spacing.empty() ? forest.leaf(k).size / settings.per_leaf : spacing[k]);
    const double t_forest = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::uint64_t first_new = p.next_id;
    coupling::Sharing<D> share{comm, {}, {}};
    if (sim.decomposition()) {
      share.owns = [&sim](const sph::Vec<D>& x) { return sim.owns(x); };
      share.fill_halo = [&sim] { sim.fill_halo(); };
    }
    const coupling::AdaptReport r = coupling::regularise_on<D>(forest, p, c, settings, spacing, share, &sim.work().neighbours);
    if (r.changed()) {
      return_stress_to_yield(p, sim.params(), first_new);
      if (evaluate) sim.reevaluate_keeping(r.kept);
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log(fmt::format("regularised at step {}, t = {:.6g} us: {} leaves ({} in the band, lead {:.4g} um, reach {:.4g} um), "
                    "{} -> {} particles ({} remapped in {} leaves, {} created), {:.3e} of kinetic "
                    "energy to heat, {} orphans, {} dropped, {} particles coarser than their leaf ({} split), {} empty leaves filled; {:.3g} s "
                    "({:.3g} s classifying, building the forest and, in mode grid, its h field{})",
                    sim.steps(), sim.time(), r.leaves, std::count(band.begin(), band.end(), 1), lead * 1e3, reach_distance() * 1e3, r.before, r.after,
                    r.remapped, r.remapped_leaves, r.created, r.transfer.kinetic_to_heat, r.transfer.orphans,
                    r.transfer.dropped, r.stranded, r.split, r.filled, dt, t_forest, clock.in_steps(dt)));
    if (zoning == Zoning::ahead && r.split > 0)
      log(fmt::format("warning: {} shocked, burning or disturbed particles were coarser than their leaf and were split to its "
                      "level: a wave reached coarse material before it was refined, and what it did "
                      "there is resolved at the coarse spacing (refine more often: a smaller "
                      "resolution.regularise_every; or resolution.mode = standard)",
                      r.split));
  }

  // The last forest as a mesh of its leaves (lines, quadrilaterals, hexahedra) with each
  // leaf's level, band flag, smoothing length and particle spacing; none before the first.
  std::optional<io::SnapshotData> grid_snapshot(double t) const {
    if (leaves.empty()) return std::nullopt;
    constexpr int corners = 1 << D;
    // XDMF's node order: counter-clockwise around the lower face, then the upper face.
    constexpr int order2[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    io::SnapshotData g;
    g.time = t;
    g.topology = D == 1 ? "Polyline" : D == 2 ? "Quadrilateral" : "Hexahedron";
    g.cells = leaves.size();
    g.nodes_per_cell = corners;
    g.n = corners * leaves.size();
    std::vector<double> xyz(3 * g.n, 0.0), h(leaves.size()), spacing(leaves.size());
    std::vector<std::int64_t> level(leaves.size()), in_band(leaves.size());
    g.connectivity.resize(g.n);
    for (std::size_t k = 0; k < leaves.size(); ++k) {
      const auto& leaf = leaves[k];
      for (int c = 0; c < corners; ++c) {
        const std::size_t node = corners * k + static_cast<std::size_t>(c);
        int bit[3] = {c & 1, 0, 0};
        if constexpr (D >= 2) {
          bit[0] = order2[c % 4][0];
          bit[1] = order2[c % 4][1];
          bit[2] = c / 4;
        }
        for (int d = 0; d < D; ++d) xyz[3 * node + d] = leaf.lo[d] + bit[d] * leaf.size;
        g.connectivity[node] = static_cast<std::int64_t>(node);
      }
      level[k] = leaf.level;
      in_band[k] = band[k];
      h[k] = leaf_h[k];
      spacing[k] = leaf_h[k] / settings.h_over_dx;
    }
    g.vectors.emplace_back("position", std::move(xyz));
    g.labels.emplace_back("level", std::move(level));
    g.labels.emplace_back("band", std::move(in_band));
    g.scalars.emplace_back("smoothing_length", std::move(h));
    g.scalars.emplace_back("particle_spacing", std::move(spacing));
    return g;
  }

 private:
  // The band's reach toward pristine material: lead_factor (1.5) times as far as each seed's
  // signal (c + |v|) runs in the N steps to the next regularisation (at the last step's dt;
  // before the first, the CFL bound on it), plus h_fine + h_coarse: SPH's precursor runs a
  // few h ahead of the shock above the pristine tolerance, and a coarse particle it reaches
  // before it is refined stays coarse in the band (with h_fine + h of the next level only,
  // the 1D inert impact's plateau rose by 2.6 %).
  coupling::SeedBand<D> seed_band(const Simulation<D>& sim, const coupling::Classified<D>& c) const {
    const auto& p = sim.particles();
    std::vector<double> signal(p.n_real);
    double fastest = 0, h_min = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < p.n_real; ++a) {
      h_min = std::min(h_min, p.h[a]);
      signal[a] = p.c[a] + p.v[a].norm();
      if (coupling::draws_band(c.kind[a])) fastest = std::max(fastest, signal[a]);
    }
    fastest = sim.comm().max(fastest);
    h_min = sim.comm().min(h_min);
    const double dt = sim.dt() > 0 ? sim.dt() : (fastest > 0 ? cfl * h_min / fastest : 0.0);
    const double travel = settings.lead_factor * static_cast<double>(std::max(every, 1L)) * dt;
    const double precursor = settings.h_over_dx * settings.fine_spacing * (1.0 + std::ldexp(1.0, settings.levels));
    return coupling::SeedBand<D>(p, c, signal, travel, precursor, reach_distance(), fastest);
  }

  // How far the band reaches from the seeds in any case: h_fine + h of the next level, the
  // reach between a fine particle and its coarser neighbour (the forest is 2:1 balanced
  // across faces, edges and corners, so the leaves beside the band are one level coarser).
  // Toward quiet material, which has no precursor to keep out, nothing more is needed.
  double reach_distance() const {
    return settings.h_over_dx * settings.fine_spacing * (1.0 + (settings.levels > 0 ? 2.0 : 1.0));
  }

  // Mode d: the particle spacing per leaf from the smoothing-length field, the leaves'
  // own h (eta times their level's spacing) as targets, face neighbours' h within 1.25.
  std::vector<double> h_field_spacing(const grid::Forest<D>& f, const parallel::Comm& comm) const {
    coupling::HFieldProblem q;
    for (std::size_t k = 0; k < f.size(); ++k) {
      q.volume.push_back(std::pow(f.leaf(k).size, D));
      q.h_target.push_back(settings.h_over_dx * f.leaf(k).size / settings.per_leaf);
    }
    q.h_min = settings.h_over_dx * settings.fine_spacing;
    for (const auto& face : f.faces()) q.faces.emplace_back(face.low, face.high);
    q.lambda = settings.tree_size();
    const coupling::HFieldResult h = coupling::solve_h_field(q, {}, comm);
    std::vector<double> spacing(f.size());
    for (std::size_t k = 0; k < f.size(); ++k) spacing[k] = h.h[k] / settings.h_over_dx;
    return spacing;
  }

  // A created particle's stress is a mean of stresses inside their yield surfaces; its own
  // surface (hardened by its own mean plastic strain) may be smaller: returned to it.
  static void return_stress_to_yield(sph::ParticleSet<D>& p, const sph::SphParams& prm, std::uint64_t first_new) {
    if (!p.has_strength()) return;
    for (std::size_t a = 0; a < p.n_real; ++a) {
      if (p.id[a] < first_new) continue;
      const sph::StrengthParams* str = sph::strength_of(prm, p.material[a]);
      if (!str) continue;
      if (!p.failed.empty() && p.failed[a]) {
        p.S[a].setZero();
        continue;
      }
      sph::radial_return<D>(p.S[a], str->flow_stress(p.eps_p[a]), str->G);
    }
  }
};

}  // namespace ignis
