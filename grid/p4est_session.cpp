#include "grid/p4est_session.hpp"

#include <mpi.h>
#include <p4est.h>
#include <sc.h>

#include <cstdlib>

namespace ignis::grid {

void ensure_p4est() {
  static bool done = false;
  if (done) return;
  int mpi_ready = 0;
  MPI_Initialized(&mpi_ready);
  if (!mpi_ready) MPI_Init(nullptr, nullptr);
  // No signal catching: ignis's run owns SIGINT and SIGTERM (src/driver/interrupt.hpp).
  sc_init(MPI_COMM_WORLD, 0, 0, nullptr, SC_LP_ERROR);
  p4est_init(nullptr, SC_LP_ERROR);
  static const bool owns_mpi = !mpi_ready;
  std::atexit([] {
    sc_finalize();
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owns_mpi && !finalized) MPI_Finalize();
  });
  done = true;
}

}  // namespace ignis::grid
