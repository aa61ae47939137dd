// The smoothing-length field (issue 12, item 4): the QP's optimality conditions, the bounds and
// face ratios after limiting, a 1D chain against its analytic envelope, a uniform target kept,
// bad inputs named, and a 10^5-leaf lattice timed (printed, not asserted).
#include "coupling/h_field.hpp"
#include "coupling/petsc_context.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using ignis::coupling::HFieldOptions;
using ignis::coupling::HFieldProblem;
using ignis::coupling::HFieldResult;
using ignis::coupling::solve_h_field;
using ignis::coupling::solve_h_field_qp;

// An nx x ny lattice of leaves, faces between left-right and up-down neighbours.
void lattice(HFieldProblem& p, std::size_t nx, std::size_t ny) {
  const auto id = [nx](std::size_t x, std::size_t y) { return y * nx + x; };
  p.faces.clear();
  for (std::size_t y = 0; y < ny; ++y)
    for (std::size_t x = 0; x < nx; ++x) {
      if (x + 1 < nx) p.faces.emplace_back(id(x, y), id(x + 1, y));
      if (y + 1 < ny) p.faces.emplace_back(id(x, y), id(x, y + 1));
    }
}

void chain(HFieldProblem& p, std::size_t n) {
  p.faces.clear();
  for (std::size_t i = 0; i + 1 < n; ++i) p.faces.emplace_back(i, i + 1);
}

// A lattice with random volumes, face weights and targets between h_min / 2 (raised to
// h_min) and 8 h_min, with a band of fine targets: upper bounds both active and inactive.
HFieldProblem random_lattice(std::size_t nx, std::size_t ny, double lambda, unsigned seed) {
  HFieldProblem p;
  const std::size_t n = nx * ny;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  p.h_min = 1e-5;
  p.lambda = lambda;
  p.g = 1.25;
  p.volume.resize(n);
  p.h_target.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t x = i % nx;
    p.volume[i] = 0.5 + unit(rng);
    const bool band = x >= nx / 3 && x < nx / 3 + 2;
    p.h_target[i] = band ? p.h_min * (0.5 + unit(rng)) : p.h_min * (1.0 + 7.0 * unit(rng));
  }
  lattice(p, nx, ny);
  p.face_weight.resize(p.faces.size());
  for (auto& a : p.face_weight) a = 0.5 + unit(rng);
  return p;
}

// The gradient of J(u) = (1/mean V)[sum V (u - u*)^2 + lambda sum A (u_i - u_j)^2], u* = ln of
// the target raised to h_min, written out independently of the solver.
std::vector<double> objective_gradient(const HFieldProblem& p, const std::vector<double>& u) {
  const std::size_t n = u.size();
  double mean = 0.0;
  for (double v : p.volume) mean += v;
  mean /= static_cast<double>(n);
  std::vector<double> grad(n);
  for (std::size_t i = 0; i < n; ++i)
    grad[i] = 2.0 * p.volume[i] * (u[i] - std::log(std::max(p.h_target[i], p.h_min))) / mean;
  for (std::size_t f = 0; f < p.faces.size(); ++f) {
    const auto [i, j] = p.faces[f];
    const double a = p.face_weight.empty() ? 1.0 : p.face_weight[f];
    const double r = 2.0 * p.lambda * a * (u[i] - u[j]) / mean;
    grad[i] += r;
    grad[j] -= r;
  }
  return grad;
}

// ensure_petsc passes -no_signal_handler: PETSc must not take over the run's SIGINT/SIGTERM
// handlers, nor SIGSEGV (OpenMPI's MPI_Init installs its own SIGSEGV handler, so the test
// compares the handlers after MPI_Init with those after PetscInitialize).
TEST(HField, PetscLeavesTheSignalsAlone) {
  int ready = 0;
  MPI_Initialized(&ready);
  if (!ready) {
    // MPI's owner finalises it: registered before ensure_petsc's handler, this runs after
    // PetscFinalize (BUILD-NOTES.md's order).
    MPI_Init(nullptr, nullptr);
    std::atexit([] {
      int done = 0;
      MPI_Finalized(&done);
      if (!done) MPI_Finalize();
    });
  }
  const int signals[] = {SIGINT, SIGTERM, SIGSEGV, SIGBUS, SIGFPE};
  std::vector<struct sigaction> before(std::size(signals));
  for (std::size_t k = 0; k < std::size(signals); ++k)
    ASSERT_EQ(sigaction(signals[k], nullptr, &before[k]), 0);
  ignis::coupling::ensure_petsc();
  for (std::size_t k = 0; k < std::size(signals); ++k) {
    struct sigaction after {};
    ASSERT_EQ(sigaction(signals[k], nullptr, &after), 0);
    EXPECT_EQ(after.sa_handler, before[k].sa_handler) << "signal " << signals[k];
  }
}

// Without the cap the lower bound ln h_min is never active where the target is above h_min:
// at a free leaf u is a weighted mean of u* and its neighbours, so no u falls below the
// smallest target (a discrete maximum principle). The capped cases make lower bounds active.
TEST(HField, QpMeetsItsOptimalityConditions) {
  for (bool capped : {false, true})
    for (double lambda : {0.3, 3.0, 30.0}) {
      HFieldProblem p = random_lattice(40, 30, lambda, 7);
      if (capped) {
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        p.h_previous.resize(p.volume.size());
        for (auto& h : p.h_previous) h = p.h_min * (1.0 + 7.0 * unit(rng));
        p.max_log_change = 0.1;
      }
      const HFieldOptions options;
      const HFieldResult r = solve_h_field_qp(p, options);
      ASSERT_TRUE(r.report.converged) << r.report.tao_reason_name;
      const auto& u = r.report.u_qp;
      const auto grad = objective_gradient(p, u);
      // TAO stops when the 2-norm of the projected gradient is below gradient_tolerance
      // sqrt(n), which bounds every component of it; the recomputation here differs from
      // TAO's by the round-off of sums of O(10) terms of size O(10) (u ~ ln 1e-5), << 1e-13.
      const double tol =
          options.gradient_tolerance * std::sqrt(static_cast<double>(u.size())) + 1e-13;
      const double u_min = std::log(p.h_min);
      std::size_t upper = 0, lower = 0, free = 0;
      for (std::size_t i = 0; i < u.size(); ++i) {
        const double u_star = std::log(std::max(p.h_target[i], p.h_min));
        double lo = u_min, hi = u_star;  // the header's rule for the cap
        if (capped) {
          const double u_prev = std::log(p.h_previous[i]);
          hi = std::max(u_min, std::min(u_star, u_prev + p.max_log_change));
          lo = std::min(hi, std::max(u_min, u_prev - p.max_log_change));
        }
        ASSERT_GE(u[i], lo) << i;
        ASSERT_LE(u[i], hi) << i;
        if (lo == hi) continue;  // the bounds coincide: any sign of the gradient holds
        if (u[i] == hi) {
          ++upper;
          EXPECT_LE(grad[i], tol) << "leaf " << i << " at its upper bound";
        } else if (u[i] == lo) {
          ++lower;
          EXPECT_GE(grad[i], -tol) << "leaf " << i << " at its lower bound";
        } else {
          ++free;
          EXPECT_LE(std::abs(grad[i]), tol) << "free leaf " << i;
        }
      }
      EXPECT_LE(r.report.projected_gradient_max, tol);
      EXPECT_GT(upper, 0u);
      EXPECT_GT(free, 0u);
      if (capped) {
        EXPECT_GT(lower, 0u);
      }
      std::printf("%s lambda %g: %zu at the upper bound, %zu at the lower, %zu free, %zu raised; "
                  "TAO %d its (%s), %d KSP its, max |PG| %.2e, %.4f s\n",
                  capped ? "capped" : "uncapped", lambda, upper, lower, free,
                  r.report.raised_targets, r.report.tao_iterations,
                  r.report.tao_reason_name.c_str(), r.report.ksp_iterations,
                  r.report.projected_gradient_max, r.report.qp_seconds);
    }
}

// The cap: coarsening is throttled to a factor exp(d) per solve, refinement is not.
TEST(HField, CapLimitsCoarseningNotRefinement) {
  HFieldProblem p;
  p.volume.assign(6, 1.0);
  p.h_target = {1e-3, 1e-3, 1e-3, 1e-5, 1e-5, 1e-5};
  p.h_previous = {1e-5, 1e-5, 1e-5, 1e-3, 1e-3, 1e-3};
  p.max_log_change = 0.1;
  p.h_min = 1e-6;
  p.lambda = 0.0;
  p.g = 100.0;
  chain(p, 6);
  const HFieldResult r = solve_h_field(p);
  ASSERT_TRUE(r.report.converged);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(r.h[i], 1e-5 * std::exp(0.1), 1e-17) << i;
  for (std::size_t i = 3; i < 6; ++i) EXPECT_EQ(r.h[i], 1e-5) << i;
}

TEST(HField, LimitedFieldMeetsEveryBoundAndFaceRatio) {
  for (double lambda : {0.0, 3.0}) {
    const HFieldProblem p = random_lattice(40, 30, lambda, 11);
    const HFieldResult r = solve_h_field(p);
    ASSERT_TRUE(r.report.converged);
    EXPECT_GT(r.report.limited, 0u);
    for (std::size_t i = 0; i < r.h.size(); ++i) {
      EXPECT_GE(r.h[i], p.h_min) << i;
      EXPECT_LE(r.h[i], std::max(p.h_target[i], p.h_min)) << i;
    }
    const double g = p.g * (1.0 + 1e-13);  // exp of sums carries a few ulps
    for (const auto& [i, j] : p.faces) {
      EXPECT_LE(r.h[j] / r.h[i], g) << i << "-" << j;
      EXPECT_LE(r.h[i] / r.h[j], g) << i << "-" << j;
    }
  }
}

TEST(HField, ChainMatchesItsAnalyticEnvelope) {
  const std::size_t n = 101, k = 37;
  const double H = 1e-3, h0 = 1e-5;
  HFieldProblem p;
  p.volume.assign(n, 2.0);
  p.h_target.assign(n, H);
  p.h_target[k] = h0;
  p.h_min = 1e-6;
  p.lambda = 0.0;
  p.g = 1.25;
  chain(p, n);
  const HFieldResult r = solve_h_field(p);
  ASSERT_TRUE(r.report.converged);
  std::size_t below = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = static_cast<double>(i > k ? i - k : k - i);
    const double expected = std::min(H, h0 * std::pow(p.g, d));
    EXPECT_NEAR(r.h[i], expected, 1e-12 * expected) << i;
    below += expected < H;
  }
  EXPECT_EQ(r.report.limited, below - 1);  // all lowered but the small leaf itself
}

TEST(HField, UniformTargetIsReturnedUnchanged) {
  HFieldProblem p;
  const std::size_t nx = 20, ny = 15;
  p.volume.assign(nx * ny, 3e-12);
  p.h_target.assign(nx * ny, 7e-5);
  p.h_min = 1e-6;
  p.lambda = 5.0;
  lattice(p, nx, ny);
  const HFieldResult r = solve_h_field(p);
  ASSERT_TRUE(r.report.converged);
  EXPECT_EQ(r.report.limited, 0u);
  for (double h : r.h) EXPECT_EQ(h, 7e-5);
}

TEST(HField, TargetBelowTheFloorIsRaisedToIt) {
  HFieldProblem p;
  p.volume.assign(5, 1.0);
  p.h_target = {1e-3, 1e-3, 1e-7, 1e-3, 1e-3};
  p.h_min = 1e-5;
  p.lambda = 1.0;
  p.g = 2.0;
  chain(p, 5);
  const HFieldResult r = solve_h_field(p);
  EXPECT_EQ(r.report.raised_targets, 1u);
  EXPECT_EQ(r.h[2], 1e-5);
  EXPECT_NEAR(r.h[1], 2e-5, 1e-12 * 2e-5);
  EXPECT_NEAR(r.h[0], 4e-5, 1e-12 * 4e-5);
}

void expect_invalid(const HFieldProblem& p, const std::string& name) {
  try {
    solve_h_field(p);
    ADD_FAILURE() << "no throw for a bad " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(HField, BadInputsThrowNamingTheInput) {
  HFieldProblem good;
  good.volume.assign(4, 1.0);
  good.h_target.assign(4, 1e-3);
  good.h_min = 1e-5;
  good.lambda = 1.0;
  chain(good, 4);
  EXPECT_NO_THROW(solve_h_field(good));

  auto p = good;
  p.h_target.pop_back();
  expect_invalid(p, "h_target");
  p = good;
  p.h_target[1] = 0.0;
  expect_invalid(p, "h_target[1]");
  p = good;
  p.volume[2] = -1.0;
  expect_invalid(p, "volume[2]");
  p = good;
  p.volume.clear();
  expect_invalid(p, "volume");
  p = good;
  p.h_min = 0.0;
  expect_invalid(p, "h_min");
  p = good;
  p.g = 1.0;
  expect_invalid(p, "g must");
  p = good;
  p.lambda = -0.1;
  expect_invalid(p, "lambda");
  p = good;
  p.lambda = std::nan("");
  expect_invalid(p, "lambda");
  p = good;
  p.faces.emplace_back(1, 4);
  expect_invalid(p, "faces[3]");
  p = good;
  p.faces.emplace_back(2, 2);
  expect_invalid(p, "faces[3]");
  p = good;
  p.face_weight = {1.0, 1.0};
  expect_invalid(p, "face_weight");
  p = good;
  p.face_weight = {1.0, -1.0, 1.0};
  expect_invalid(p, "face_weight[1]");
  p = good;
  p.h_previous = {1e-3, 1e-3};
  expect_invalid(p, "h_previous");
  p = good;
  p.h_previous = {1e-3, 1e-3, 0.0, 1e-3};
  expect_invalid(p, "h_previous[2]");
  p = good;
  p.h_previous.assign(4, 1e-3);
  p.max_log_change = 0.0;
  expect_invalid(p, "max_log_change");
}

TEST(HField, LatticeOfTenToTheFiveLeaves) {
  const std::size_t nx = 316, ny = 316, n = nx * ny;
  HFieldProblem p;
  p.volume.assign(n, 1.0);
  p.h_target.assign(n, 8e-5);
  p.h_min = 1e-5;
  p.lambda = 4.0;
  p.g = 1.25;
  // A curved front of fine targets, as a shock band would tag.
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i % nx), y = static_cast<double>(i / nx);
    const double r = std::hypot(x - 40.0, y - 40.0);
    if (std::abs(r - 200.0) < 3.0) p.h_target[i] = 1e-5;
    else if (std::abs(r - 200.0) < 12.0) p.h_target[i] = 2e-5;
  }
  lattice(p, nx, ny);
  const HFieldResult r = solve_h_field(p);
  EXPECT_TRUE(r.report.converged) << r.report.tao_reason_name;
  std::printf("%zu leaves, %zu faces: TAO %s %d its (%s), %d KSP its (+%d for the start), "
              "max |PG| %.2e; "
              "QP %.3f s, limiting %.3f s (%zu lowered), total %.3f s\n",
              n, p.faces.size(), r.report.solver.c_str(), r.report.tao_iterations,
              r.report.tao_reason_name.c_str(), r.report.ksp_iterations,
              r.report.start_ksp_iterations, r.report.projected_gradient_max,
              r.report.qp_seconds, r.report.limit_seconds,
              r.report.limited, r.report.total_seconds);
  RecordProperty("tao_iterations", r.report.tao_iterations);
  RecordProperty("ksp_iterations", r.report.ksp_iterations);
  RecordProperty("total_seconds", std::to_string(r.report.total_seconds));
}

}  // namespace
