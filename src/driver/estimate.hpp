// What a run will need, known before it allocates its scene: particles, steps, memory, disk
// and wall time. A scene larger than `kEstimateParticles` is estimated from a coarser copy
// of itself (the same deck at a larger spacing): its first step scales with the spacing
// (the CFL limit h / v_sig at the same states), its neighbours and ghosts per particle stay.
#pragma once
#include <string>

#include "src/deck/config.hpp"

namespace ignis {

inline constexpr double kEstimateParticles = 60000;

struct RunEstimate {
  double particles = 0;         // real particles at t = 0
  double ghosts_per_particle = 0;
  double neighbours = 0;        // per particle, at the first evaluation
  double first_dt = 0;          // us
  double steps = 0;             // to time.end_us at the first step (an inert run's bound)
  double particle_steps = 0;
  double memory_bytes = 0;      // the particle state, the step's workspace, the gauges
  double gauge_samples = 0;     // per gauge
  double gauge_bytes = 0;       // the gauges' share of memory_bytes
  double snapshot_bytes = 0;    // one snapshot
  double snapshots = 0;
  double output_bytes = 0;      // snapshots, a checkpoint, gauges and log
  double wall_s = 0;            // at the threads of the deck
  double coarsening = 1;        // the estimate's spacing over the deck's (1: the scene itself)
};

RunEstimate estimate_run(const RunConfig& cfg);

std::string bytes_text(double bytes);  // "3.2 MB", "1.50 GB"

// The memory the machine has free for a run (MemAvailable), 0 when unknown.
double available_memory_bytes();

// A run the machine cannot hold, refused before it starts (exit code 3).
struct ResourceRefusal : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws ResourceRefusal when the estimate exceeds the memory available or the free space
// of the file system holding `out_dir`, naming the figures and the keys to change.
void check_resources(const RunEstimate& e, const RunConfig& cfg, const std::string& out_dir);

}  // namespace ignis
