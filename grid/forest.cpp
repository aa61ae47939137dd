#include "grid/forest.hpp"

#include <mpi.h>
#include <p4est_bits.h>
#include <p4est_extended.h>
#include <sc.h>

#include <cstdlib>

namespace ignis::grid {
namespace {

void ensure_initialised() {
  static bool done = false;
  if (done) return;
  int mpi_ready = 0;
  MPI_Initialized(&mpi_ready);
  if (!mpi_ready) MPI_Init(nullptr, nullptr);
  sc_init(MPI_COMM_WORLD, 0, 0, nullptr, SC_LP_ERROR);
  p4est_init(nullptr, SC_LP_ERROR);
  // Finalise in BUILD-NOTES.md's order at exit: sc, then MPI if this started it.
  static const bool owns_mpi = !mpi_ready;
  std::atexit([] {
    sc_finalize();
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owns_mpi && !finalized) MPI_Finalize();
  });
  done = true;
}

using Tag = std::function<bool(double, double)>;

int refine_callback(p4est_t* p4est, p4est_topidx_t, p4est_quadrant_t* q) {
  const auto& tag = *static_cast<const Tag*>(p4est->user_pointer);
  const double len = static_cast<double>(P4EST_QUADRANT_LEN(q->level)) / P4EST_ROOT_LEN;
  const double x = static_cast<double>(q->x) / P4EST_ROOT_LEN + 0.5 * len;
  const double y = static_cast<double>(q->y) / P4EST_ROOT_LEN + 0.5 * len;
  return tag(x, y) ? 1 : 0;
}

}  // namespace

struct Forest2::Impl {
  p4est_connectivity_t* conn = nullptr;
  p4est_t* forest = nullptr;
};

Forest2::Forest2(int initial_level) : impl_(new Impl) {
  ensure_initialised();
  impl_->conn = p4est_connectivity_new_unitsquare();
  impl_->forest = p4est_new_ext(MPI_COMM_WORLD, impl_->conn, 0, initial_level, 1, 0, nullptr,
                                nullptr);
}

Forest2::~Forest2() {
  p4est_destroy(impl_->forest);
  p4est_connectivity_destroy(impl_->conn);
  delete impl_;
}

void Forest2::refine_where(const Tag& tag) {
  impl_->forest->user_pointer = const_cast<Tag*>(&tag);
  p4est_refine(impl_->forest, 0, refine_callback, nullptr);
  p4est_balance(impl_->forest, P4EST_CONNECT_FULL, nullptr);
  impl_->forest->user_pointer = nullptr;
}

std::size_t Forest2::leaves() const {
  return static_cast<std::size_t>(impl_->forest->global_num_quadrants);
}

}  // namespace ignis::grid
