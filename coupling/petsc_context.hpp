// PETSc for the coupling room (the smoothing-length solve of a later issue). Only this room
// includes petsc.h.
#pragma once
#include <vector>

namespace ignis::coupling {

// Initialises PETSc once per process (after MPI) and finalises it at exit.
void ensure_petsc();

// Solves the tridiagonal system (-1, 2, -1) x = b on n unknowns with PETSc's KSP (CG),
// Dirichlet zero at both ends; the relative residual tolerance is rtol.
std::vector<double> solve_laplacian_1d(const std::vector<double>& b, double rtol);

}  // namespace ignis::coupling
