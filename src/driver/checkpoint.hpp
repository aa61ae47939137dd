// checkpoint.bin in the run directory: the whole state of a run (Simulation::archive and
// the observers'), written atomically every output.checkpoint_interval_s of wall time and
// when a signal stops the run, so that `ignis run DECK --restart RUN_DIR` continues it bit
// for bit (same build, same threads). The header names the format, the dimension and the
// deck the run was started with; a restart with another deck is refused. The state streams
// between the file and the run: no copy of it is held in memory.
#pragma once
#include <functional>
#include <string>

#include "src/io/archive.hpp"

namespace ignis {

inline constexpr const char* kCheckpointFile = "checkpoint.bin";

// Writes path.tmp (header, then what `state` puts in the archive), synced and closed with
// every call checked, and renames it onto path; throws io::OutputError.
void write_checkpoint(const std::string& path, int dimension, const std::string& deck_echo,
                      const std::function<void(io::Archive&)>& state);

// Reads the checkpoint at path into `state` after checking its header against the run's
// dimension and deck echo (a DeckError names the first key that differs).
void read_checkpoint(const std::string& path, int dimension, const std::string& deck_echo,
                     const std::function<void(io::Archive&)>& state);

}  // namespace ignis
