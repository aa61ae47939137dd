// MPI for `ignis run` when a launcher started it: mpirun and srun set one of these variables
// in every rank's environment. Without them no MPI is started (a singleton start costs about
// 0.4 s, which every serial run and every sweep case would pay) and the run is serial.
#pragma once
#include <mpi.h>

#include <cstdlib>

#include "parallel/comm.hpp"

namespace ignis::parallel {

inline bool started_by_a_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

// The world of a launched run (MPI initialised once, finalised at exit after p4est and
// PETSc, which register their own finalisation later and so run theirs first), or one
// process without MPI.
inline Comm launched_world() {
  static const Comm world = [] {
    if (!started_by_a_launcher()) return Comm{};
    int ready = 0;
    MPI_Initialized(&ready);
    if (!ready) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      std::atexit([] {
        int finalized = 0;
        MPI_Finalized(&finalized);
        if (!finalized) MPI_Finalize();
      });
    }
    return Comm(MPI_COMM_WORLD);
  }();
  return world;
}

}  // namespace ignis::parallel
