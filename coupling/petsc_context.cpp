#include "coupling/petsc_context.hpp"

#include <mpi.h>
#include <petscksp.h>

#include <cstdlib>
#include <stdexcept>

namespace ignis::coupling {

void ensure_petsc() {
  PetscBool ready = PETSC_FALSE;
  PetscInitialized(&ready);
  if (ready) return;
  int mpi_ready = 0;
  MPI_Initialized(&mpi_ready);
  if (!mpi_ready) MPI_Init(nullptr, nullptr);
  // No PETSc signal handlers: ignis's run installs its own SIGINT/SIGTERM handlers (the
  // checkpoint on interrupt) and owns the process's signals. PETSc 3.18.5's default handler
  // replaces those of SIGSEGV, SIGBUS and SIGFPE (OpenMPI's; measured by h_field_test's
  // PetscLeavesTheSignalsAlone; SIGINT and SIGTERM it left alone here). PetscOptionsSetValue
  // works before PetscInitialize for this purpose.
  if (PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr) != 0)
    throw std::runtime_error("PETSc refused the option -no_signal_handler");
  if (PetscInitializeNoArguments() != 0) throw std::runtime_error("PETSc failed to initialise");
  // PETSc first, then MPI if this started it (BUILD-NOTES.md's order).
  static const bool owns_mpi = !mpi_ready;
  std::atexit([] {
    PetscFinalize();
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owns_mpi && !finalized) MPI_Finalize();
  });
}

std::vector<double> solve_laplacian_1d(const std::vector<double>& b, double rtol) {
  ensure_petsc();
  const PetscInt n = static_cast<PetscInt>(b.size());
  Mat A;
  Vec x, rhs;
  KSP ksp;
  MatCreateSeqAIJ(PETSC_COMM_SELF, n, n, 3, nullptr, &A);
  for (PetscInt i = 0; i < n; ++i) {
    if (i > 0) MatSetValue(A, i, i - 1, -1.0, INSERT_VALUES);
    MatSetValue(A, i, i, 2.0, INSERT_VALUES);
    if (i + 1 < n) MatSetValue(A, i, i + 1, -1.0, INSERT_VALUES);
  }
  MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY);
  VecCreateSeq(PETSC_COMM_SELF, n, &rhs);
  VecDuplicate(rhs, &x);
  for (PetscInt i = 0; i < n; ++i) VecSetValue(rhs, i, b[static_cast<std::size_t>(i)], INSERT_VALUES);
  VecAssemblyBegin(rhs);
  VecAssemblyEnd(rhs);
  KSPCreate(PETSC_COMM_SELF, &ksp);
  KSPSetOperators(ksp, A, A);
  KSPSetType(ksp, KSPCG);
  KSPSetTolerances(ksp, rtol, PETSC_DEFAULT, PETSC_DEFAULT, 10 * n);
  KSPSolve(ksp, rhs, x);
  KSPConvergedReason reason;
  KSPGetConvergedReason(ksp, &reason);
  std::vector<double> out(b.size());
  const PetscScalar* xs;
  VecGetArrayRead(x, &xs);
  for (PetscInt i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = xs[i];
  VecRestoreArrayRead(x, &xs);
  KSPDestroy(&ksp);
  VecDestroy(&x);
  VecDestroy(&rhs);
  MatDestroy(&A);
  if (reason < 0) throw std::runtime_error("PETSc KSP did not converge");
  return out;
}

}  // namespace ignis::coupling
