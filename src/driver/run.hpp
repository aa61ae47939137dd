// One simulation from a validated deck to a complete run directory.
#pragma once
#include <cstdio>
#include <string>

#include "src/deck/deck.hpp"

namespace ignis {

struct RunOutcome {
  int exit_code = 0;       // 0: reached the end time
  std::string exit = "ok"; // or why not
  long steps = 0;
  double wall_s = 0;
  std::string report;      // the run's figures in a few lines, for people
};

struct RunOptions {
  bool overwrite = false;  // clear a directory holding another run (else refused)
  bool restart = false;    // continue the run of out_dir from its checkpoint
  bool force = false;      // run even where the estimate exceeds the memory or the disk
};

// Runs the deck into `out_dir`; progress goes to `progress` (may be null for silence).
// A failure (NaN, imaginary sound speed, step collapse, a failed write, a signal) writes the
// last state as a snapshot and a summary with `exit` saying why, and returns exit code 2.
// Throws ResourceRefusal (estimate.hpp) before anything is allocated or written when the
// machine cannot hold the run, and io::OutputError when the directory cannot be used.
RunOutcome run_simulation(const deck::Deck& deck, const std::string& out_dir,
                          std::FILE* progress = stderr, const RunOptions& options = {});

// What `ignis info` prints: particles, h, the first step, steps, memory, output and wall
// time, estimated without building the scene (estimate.hpp).
std::string describe_run(const deck::Deck& deck);

}  // namespace ignis
