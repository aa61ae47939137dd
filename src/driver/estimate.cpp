#include "src/driver/estimate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/driver/simulation.hpp"
#include "src/io/particle_snapshot.hpp"
#include "src/io/run_directory.hpp"
#include "src/io/snapshot.hpp"
#include "src/scene/make_scene.hpp"

namespace ignis {
namespace {

// Particle-steps per second on one thread, the slower figures of bench/RESULTS.md (every
// particle evaluated, none skipped at rest): the wall time is an order of magnitude.
constexpr double kRatePerThread[3] = {8e6, 1.4e6, 2.8e5};

// Bytes per particle: the registered fields, the rates of an evaluation and the step's
// copies of the state (vectors of D, tensors of D x D where strength or gradients need them),
// and per neighbour entry: the lists and pair forces of both ends of a step and the search's
// scratch. Checked against the peak resident size of runs in bench/RESULTS.md.
double bytes_per_particle(int D, bool tensors) {
  return 8.0 * (10 * D + 40) + (tensors ? 6.0 : 1.0) * 8.0 * D * D;
}
double bytes_per_entry(int D) { return 2 * (4.0 + 8.0 * D) + 5.0; }

template <int D>
RunEstimate estimate_scene(const RunConfig& cfg) {
  RunEstimate e;
  e.particles = scene_particles(cfg);
  RunConfig coarse = cfg;
  e.coarsening = std::max(1.0, std::pow(e.particles / kEstimateParticles, 1.0 / D));
  coarse.scene.dx *= e.coarsening;
  coarse.gas.dx *= e.coarsening;
  Simulation<D> sim(make_scene<D>(coarse), coarse.sph, step_settings(coarse), coarse.reaction);
  sim.start();
  const auto& p = sim.particles();
  e.ghosts_per_particle = static_cast<double>(p.n_ghost()) / std::max<std::size_t>(1, p.n_real);
  e.neighbours = sim.work().neighbours.mean();
  e.first_dt = sph::stable_dt(p, sim.work().rates, cfg.cfl) / e.coarsening;
  if (cfg.first_dt > 0) e.first_dt = std::min(e.first_dt, cfg.first_dt);
  e.steps = std::ceil(cfg.t_end / e.first_dt);
  e.particle_steps = e.steps * e.particles;
  const bool tensors = p.has_strength() || cfg.sph.dissipation.reconstruct ||
                       cfg.sph.dissipation.mode == sph::Switch::cullen_dehnen;
  const double all = e.particles * (1 + e.ghosts_per_particle);
  e.gauge_samples = std::floor(cfg.t_end / cfg.gauge_interval) + 2;
  const double gauge_bytes = e.gauge_samples * (1 + 3.0 * static_cast<double>(cfg.gauge_depths.size())) * 8.0;
  e.gauge_bytes = 2 * gauge_bytes;
  e.snapshot_bytes = static_cast<double>(io::snapshot_bytes(io::snapshot_of(p, 0.0))) /
                         std::max<std::size_t>(1, p.n_real) * e.particles + 4096;
  // Two of them at once: the vector growth of the sample tables; and one snapshot's arrays;
  // and the process itself (its libraries: 19 MB resident for a run of 60 particles).
  e.memory_bytes = 20e6 + all * bytes_per_particle(D, tensors) +
                   e.particles * e.neighbours * bytes_per_entry(D) + 2 * gauge_bytes + e.snapshot_bytes;
  // A regularisation holds the new particle set and the transfer's weights beside the old.
  if (cfg.regularise_every > 0) e.memory_bytes += e.particles * (bytes_per_particle(D, tensors) + 64.0);
  e.snapshots = cfg.snapshots ? std::floor(cfg.t_end / cfg.snapshot_interval) + 2 : 0;
  // A checkpoint holds the state, the rates and the lists; gauges are text of ~20 bytes a
  // number in three tables.
  const double checkpoint = e.memory_bytes - e.snapshot_bytes;
  e.output_bytes = e.snapshots * e.snapshot_bytes + 2 * checkpoint + 2.5 * gauge_bytes + 1e6;
  e.wall_s = e.particle_steps / (kRatePerThread[D - 1] * cfg.threads);
  return e;
}

}  // namespace

std::string bytes_text(double b) {
  if (b >= 1e12) return fmt::format("{:.3g} TB", b / 1e12);
  if (b >= 1e9) return fmt::format("{:.2f} GB", b / 1e9);
  if (b >= 1e6) return fmt::format("{:.1f} MB", b / 1e6);
  return fmt::format("{:.0f} kB", b / 1e3);
}

RunEstimate estimate_run(const RunConfig& cfg) {
  switch (cfg.scene.dimension) {
    case 1: return estimate_scene<1>(cfg);
    case 2: return estimate_scene<2>(cfg);
    default: return estimate_scene<3>(cfg);
  }
}

double available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string key;
    double kb = 0;
    if (s >> key >> kb && key == "MemAvailable:") return kb * 1024.0;
  }
  return 0;
}

void check_resources(const RunEstimate& e, const RunConfig& cfg, const std::string& out_dir) {
  const std::string scale =
      is_gas_scene(cfg.scene.kind) ? "gas.dx" : "resolution.d_over_dx (or the pellet's size)";
  const double memory = available_memory_bytes();
  if (memory > 0 && e.memory_bytes > memory) {
    const bool gauges = e.gauge_bytes > 0.5 * e.memory_bytes;
    throw ResourceRefusal(fmt::format(
        "the run needs about {} of memory ({}) and the machine has {} available: {}, or pass "
        "--force to run anyway",
        bytes_text(e.memory_bytes),
        gauges ? fmt::format("{:.3g} samples per gauge", e.gauge_samples)
               : fmt::format("{:.3g} particles, {:.0f} neighbours each", e.particles, e.neighbours),
        bytes_text(memory), gauges ? "raise gauges.interval_ns" : "lower " + scale));
  }
  const double disk = static_cast<double>(io::free_space(out_dir));
  if (e.output_bytes > disk)
    throw ResourceRefusal(fmt::format(
        "the run writes about {} ({:.0f} snapshots of {}, checkpoints and gauges) and {} has {} "
        "free: raise output.snapshot_interval_us, set output.snapshots = false, lower {} or "
        "gauges.interval_ns's sample count, or pass --force to run anyway",
        bytes_text(e.output_bytes), e.snapshots, bytes_text(e.snapshot_bytes),
        io::existing_parent(out_dir), bytes_text(disk), scale));
}

}  // namespace ignis
