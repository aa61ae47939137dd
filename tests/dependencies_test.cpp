// The grid and coupling rooms link and drive p4est and PETSc (the Debian builds).
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/petsc_context.hpp"
#include "grid/forest.hpp"

TEST(Dependencies, P4estRefinesAndBalances) {
  ignis::grid::Forest<2> f({0.0, 0.0}, 1.0, {1, 1}, 2, 6);  // 4 x 4 leaves
  EXPECT_EQ(f.size(), 16u);
  // Refine the one leaf containing the corner (0.1, 0.1): 16 - 1 + 4 = 19 leaves; the 2:1
  // balance needs nothing more after a single level.
  std::vector<int> tags(f.size(), 0);
  tags[f.locate({0.1, 0.1})] = 1;
  f.adapt(tags);
  EXPECT_EQ(f.size(), 19u);
}

TEST(Dependencies, PetscSolvesTheDiscreteLaplacian) {
  // -x_{i-1} + 2 x_i - x_{i+1} = 1 with zero ends has x_i = (i+1)(n-i)/2 exactly.
  const int n = 50;
  const auto x = ignis::coupling::solve_laplacian_1d(std::vector<double>(n, 1.0), 1e-12);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(x[i], 0.5 * (i + 1) * (n - i), 1e-8 * n * n);
}
