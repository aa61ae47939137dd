// The smoothing-length field of the adaptive grid (issue 12, item 4), solved with PETSc's TAO.
// The problem is a plain description of the leaf graph, independent of p4est or any grid
// library; no PETSc type appears here (only coupling/*.cpp includes petsc headers).
//
// In u = ln h, with u* = ln h_target:
//
//   minimise  J(u) = (1 / mean V) [ sum_i V_i (u_i - u*_i)^2 + lambda sum_f A_f (u_i - u_j)^2 ]
//   subject to ln h_min <= u_i <= u*_i  (narrowed by an optional cap on the change, below),
//
// a convex bound-constrained quadratic program (the constant factor 1 / mean V changes nothing
// but makes J's Hessian diagonal O(1), so that one gradient tolerance means the same on any
// grid scale). Working in ln h makes a bound on the ratio of face neighbours a bound on the
// jump of u. The QP smooths but cannot bound that jump, so a gradient-limiting pass follows
// (Persson 2006, in ln h): u_i <- min(u_i, min over faces (i, j) of u_j + ln g), to the fixed
// point (a multi-source Dijkstra). It only lowers u, and never below ln h_min, so afterwards
//   h_min <= h_i <= h_target_i   and   h_j <= g h_i on every face.
#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "parallel/comm.hpp"

namespace ignis::coupling {

struct HFieldProblem {
  std::vector<double> volume;    // V_i > 0: each leaf's weight (its volume)
  std::vector<double> h_target;  // > 0: the tags' target smoothing length per leaf
  double h_min = 0.0;            // > 0: the floor of h
  // The face graph: pairs of leaf indices (i != j, both < n); face_weight[f] >= 0 is A_f (the
  // face area, or 1). An empty face_weight means 1 on every face.
  std::vector<std::pair<std::size_t, std::size_t>> faces;
  std::vector<double> face_weight;
  double lambda = 0.0;  // >= 0: the smoothness weight (units of V / A: a length)
  double g = 1.25;      // > 1: the largest allowed ratio h_j / h_i between face neighbours
  // Optional (empty: no cap): the previous field per leaf and the cap d > 0 on the change of
  // ln h from it. The QP's bounds become max(ln h_min, ln h_prev - d) <= u <=
  // min(u*, ln h_prev + d) where that interval is not empty; where it is, h_min and the target
  // win (a leaf whose target fell by more than d gets its target: the tags need that
  // resolution now). The limiting pass may lower u further, below ln h_prev - d: the face
  // ratio is the hard bound, the cap only on the QP's solution.
  std::vector<double> h_previous;
  double max_log_change = 0.1;
};

struct HFieldOptions {
  // TAO stops when the root mean square of the projected gradient of J is below this: its
  // 2-norm below gradient_tolerance sqrt(n), which bounds every component of it (the relative
  // tolerances are off). 1e-9 is near what round-off allows on 10^5 leaves.
  double gradient_tolerance = 1e-9;
  int max_iterations = 1000;
};

struct HFieldReport {
  std::string solver;              // the TAO type used ("bnls" unless -h_field_tao_type says)
  int tao_iterations = 0;
  int ksp_iterations = 0;          // the linear iterations of all TAO iterations together
  int start_ksp_iterations = 0;    // CG iterations of the start (the projected Helmholtz filter)
  int tao_reason = 0;              // TaoConvergedReason (> 0 converged, < 0 diverged)
  std::string tao_reason_name;     // its name, e.g. "CONVERGED_GATOL"
  bool converged = false;
  // max_i |projected gradient of J|_i at the QP solution, computed here, not by TAO.
  double projected_gradient_max = 0.0;
  double objective = 0.0;          // J at the QP solution
  std::size_t raised_targets = 0;  // leaves whose h_target < h_min, raised to h_min
  std::size_t limited = 0;         // leaves the gradient-limiting pass lowered
  double qp_seconds = 0.0;         // wall time of assembly and TAO solve
  double limit_seconds = 0.0;      // wall time of the limiting pass
  double total_seconds = 0.0;      // wall time of solve_h_field
  std::vector<double> u_qp;        // ln h of the QP solution, before the limiting pass
};

struct HFieldResult {
  std::vector<double> h;  // the smoothing length per leaf
  HFieldReport report;
};

// Throws std::invalid_argument naming the bad input (volume, h_target, h_min, faces,
// face_weight, lambda, g, h_previous, max_log_change). A target below h_min cannot be met with h >= h_min: such a target
// is raised to h_min (the finest h allowed is what a leaf asking for finer gets), counted in
// report.raised_targets. Does not throw if TAO stops unconverged: report.converged says so,
// and the limiting pass still makes every bound and face ratio hold.
// Initialises PETSc (ensure_petsc) on first use. TAO reads PETSc's options under the prefix
// h_field_ (-h_field_tao_monitor, -h_field_tao_type, ...).
// Over the ranks of `comm` (a collective call: every rank passes the same problem, as every
// rank of a distributed run holds the same forest), the QP's matrix, vectors, KSP and TAO live
// on that communicator, each rank owning a contiguous block of the leaves' rows; the solution
// is gathered and the limiting pass repeated on every rank, so every rank returns the same h.
// It equals the serial one within the solver's tolerance (the ranks sum in other orders).
HFieldResult solve_h_field(const HFieldProblem& problem, const HFieldOptions& options = {},
                           const parallel::Comm& comm = {});

// The bound-constrained QP alone: ln h before limiting, with the report's TAO fields set.
HFieldResult solve_h_field_qp(const HFieldProblem& problem, const HFieldOptions& options = {},
                              const parallel::Comm& comm = {});

// The gradient-limiting pass on u = ln h in place: u_i <- min(u_i, u_j + ln g) over faces to
// the fixed point. Returns how many entries it lowered. Expects a validated problem's faces.
std::size_t limit_log_gradient(std::vector<double>& u,
                               const std::vector<std::pair<std::size_t, std::size_t>>& faces,
                               double g);

}  // namespace ignis::coupling
