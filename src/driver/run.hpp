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

// Runs the deck into `out_dir`; progress goes to `progress` (may be null for silence).
// A failure (NaN, imaginary sound speed, step collapse) writes the last state as a snapshot
// and a summary with `exit` saying why, and returns a non-zero exit code.
RunOutcome run_simulation(const deck::Deck& deck, const std::string& out_dir,
                          std::FILE* progress = stderr);

// What `ignis info` prints: particle counts, h, the first step, estimated steps and memory.
std::string describe_run(const deck::Deck& deck);

}  // namespace ignis
