// checkpoint.bin in the run directory: the whole state of a run (Simulation::archive and
// the observers'), written atomically every output.checkpoint_interval_s of wall time and
// when a signal stops the run, so that `ignis run DECK --restart RUN_DIR` continues it bit
// for bit (same build, same threads). The header names the format, the dimension and the
// deck the run was started with; a restart with another deck is refused.
#pragma once
#include <string>

#include "src/io/archive.hpp"

namespace ignis {

inline constexpr const char* kCheckpointFile = "checkpoint.bin";

void write_checkpoint(const std::string& path, int dimension, const std::string& deck_echo,
                      const io::Archive& state);

// The state of the checkpoint at path, after checking its header against the run's
// dimension and deck echo (a DeckError names the first key that differs).
io::Archive read_checkpoint(const std::string& path, int dimension, const std::string& deck_echo);

}  // namespace ignis
