#include "coupling/h_field.hpp"

#include "coupling/petsc_context.hpp"

#include <petscksp.h>
#include <petsctao.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>
#include <string>

namespace ignis::coupling {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void check(PetscErrorCode code, const char* what) {
  if (code != 0) throw std::runtime_error(std::string("PETSc failed in ") + what);
}

// Owners of the PETSc objects, so that a throw between creation and the end leaks nothing.
struct VecOwner {
  Vec v = nullptr;
  ~VecOwner() { VecDestroy(&v); }
};
struct MatOwner {
  Mat m = nullptr;
  ~MatOwner() { MatDestroy(&m); }
};
struct TaoOwner {
  Tao t = nullptr;
  ~TaoOwner() { TaoDestroy(&t); }
};

void validate(const HFieldProblem& p) {
  const std::size_t n = p.volume.size();
  if (n == 0) throw std::invalid_argument("volume: no leaves");
  if (p.h_target.size() != n)
    throw std::invalid_argument("h_target: " + std::to_string(p.h_target.size()) +
                                " entries for " + std::to_string(n) + " leaves (volume)");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.volume[i] > 0.0) || !std::isfinite(p.volume[i]))
      throw std::invalid_argument("volume[" + std::to_string(i) + "] must be finite and > 0");
    if (!(p.h_target[i] > 0.0) || !std::isfinite(p.h_target[i]))
      throw std::invalid_argument("h_target[" + std::to_string(i) + "] must be finite and > 0");
  }
  if (!(p.h_min > 0.0) || !std::isfinite(p.h_min))
    throw std::invalid_argument("h_min must be finite and > 0");
  if (!(p.lambda >= 0.0) || !std::isfinite(p.lambda))
    throw std::invalid_argument("lambda must be finite and >= 0");
  if (!(p.g > 1.0) || !std::isfinite(p.g)) throw std::invalid_argument("g must be finite and > 1");
  if (!p.face_weight.empty() && p.face_weight.size() != p.faces.size())
    throw std::invalid_argument("face_weight: " + std::to_string(p.face_weight.size()) +
                                " entries for " + std::to_string(p.faces.size()) + " faces");
  for (std::size_t f = 0; f < p.faces.size(); ++f) {
    const auto [i, j] = p.faces[f];
    if (i >= n || j >= n)
      throw std::invalid_argument("faces[" + std::to_string(f) + "] = (" + std::to_string(i) +
                                  ", " + std::to_string(j) + "): a leaf index out of range (n = " +
                                  std::to_string(n) + ")");
    if (i == j)
      throw std::invalid_argument("faces[" + std::to_string(f) + "]: leaf " + std::to_string(i) +
                                  " faces itself");
  }
  for (std::size_t f = 0; f < p.face_weight.size(); ++f)
    if (!(p.face_weight[f] >= 0.0) || !std::isfinite(p.face_weight[f]))
      throw std::invalid_argument("face_weight[" + std::to_string(f) + "] must be finite and >= 0");
  if (!p.h_previous.empty()) {
    if (p.h_previous.size() != n)
      throw std::invalid_argument("h_previous: " + std::to_string(p.h_previous.size()) +
                                  " entries for " + std::to_string(n) + " leaves (volume)");
    for (std::size_t i = 0; i < n; ++i)
      if (!(p.h_previous[i] > 0.0) || !std::isfinite(p.h_previous[i]))
        throw std::invalid_argument("h_previous[" + std::to_string(i) +
                                    "] must be finite and > 0");
    if (!(p.max_log_change > 0.0) || std::isnan(p.max_log_change))
      throw std::invalid_argument("max_log_change must be > 0");
  }
}

// The QP in the shifted unknown v = u - u*: the bounds become ln h_min - u* <= v <= 0, the
// start v = 0 is feasible, and J(0) = 0 for a uniform target. J(v) = (1/Vm) [sum V v^2 + lambda sum A (v_i - v_j + u*_i - u*_j)^2].
struct QpContext {
  const HFieldProblem* p;
  const std::vector<double>* u_star;
  double scale;  // 1 / mean V
  Mat H;         // 2 scale (diag V + lambda L_A)
  Vec b;         // 2 scale lambda L_A u*: the gradient at v = 0
};

double face_weight(const HFieldProblem& p, std::size_t f) {
  return p.face_weight.empty() ? 1.0 : p.face_weight[f];
}

PetscErrorCode objective_and_gradient(Tao, Vec v, PetscReal* f, Vec grad, void* ctx_ptr) {
  PetscFunctionBeginUser;
  const auto& c = *static_cast<QpContext*>(ctx_ptr);
  const auto& p = *c.p;
  const auto& us = *c.u_star;
  const PetscScalar* x;
  PetscCall(VecGetArrayRead(v, &x));
  double sum = 0.0;
  for (std::size_t i = 0; i < p.volume.size(); ++i) sum += p.volume[i] * x[i] * x[i];
  double smooth = 0.0;
  for (std::size_t k = 0; k < p.faces.size(); ++k) {
    const auto [i, j] = p.faces[k];
    const double jump = x[i] - x[j] + us[i] - us[j];
    smooth += face_weight(p, k) * jump * jump;
  }
  PetscCall(VecRestoreArrayRead(v, &x));
  *f = c.scale * (sum + p.lambda * smooth);
  PetscCall(MatMult(c.H, v, grad));
  PetscCall(VecAXPY(grad, 1.0, c.b));
  PetscFunctionReturn(0);
}

// The Hessian is constant and assembled before the solve.
PetscErrorCode hessian(Tao, Vec, Mat, Mat, void*) { return 0; }

}  // namespace

std::size_t limit_log_gradient(std::vector<double>& u,
                               const std::vector<std::pair<std::size_t, std::size_t>>& faces,
                               double g) {
  const std::size_t n = u.size();
  const double step = std::log(g);
  // The face graph as adjacency lists (CSR).
  std::vector<std::size_t> start(n + 1, 0), adj(2 * faces.size());
  for (const auto& [i, j] : faces) {
    ++start[i + 1];
    ++start[j + 1];
  }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (const auto& [i, j] : faces) {
    adj[fill[i]++] = j;
    adj[fill[j]++] = i;
  }
  // Dijkstra from every leaf at once, u as the initial distances and ln g per face: each leaf
  // is settled at min_j (u_j + ln g * hops(i, j)), the largest field below u with jumps <= ln g.
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t i = 0; i < n; ++i) queue.emplace(u[i], i);
  std::vector<char> lowered(n, 0);
  std::size_t count = 0;
  while (!queue.empty()) {
    const auto [ui, i] = queue.top();
    queue.pop();
    if (ui != u[i]) continue;  // a stale entry: i was lowered since
    const double candidate = ui + step;
    for (std::size_t k = start[i]; k < start[i + 1]; ++k) {
      const std::size_t j = adj[k];
      if (candidate < u[j]) {
        u[j] = candidate;
        queue.emplace(candidate, j);
        if (!lowered[j]) {
          lowered[j] = 1;
          ++count;
        }
      }
    }
  }
  return count;
}

HFieldResult solve_h_field_qp(const HFieldProblem& p, const HFieldOptions& options) {
  validate(p);
  if (!(options.gradient_tolerance > 0.0))
    throw std::invalid_argument("gradient_tolerance must be > 0");
  if (options.max_iterations < 1) throw std::invalid_argument("max_iterations must be >= 1");
  ensure_petsc();
  const auto t0 = Clock::now();  // PETSc's one-off initialisation is not the solve's cost

  const std::size_t n = p.volume.size();
  HFieldResult result;
  HFieldReport& report = result.report;

  const double u_min = std::log(p.h_min);
  std::vector<double> u_star(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (p.h_target[i] < p.h_min) {
      u_star[i] = u_min;
      ++report.raised_targets;
    } else {
      u_star[i] = std::log(p.h_target[i]);
    }
  }
  // The bounds on u: [ln h_min, u*], narrowed by the cap to [ln h_prev - d, ln h_prev + d]
  // where that does not cross them: h_min and the target win over the cap.
  std::vector<double> u_lower(n, u_min), u_upper(u_star);
  if (!p.h_previous.empty())
    for (std::size_t i = 0; i < n; ++i) {
      const double u_prev = std::log(p.h_previous[i]);
      u_upper[i] = std::max(u_min, std::min(u_star[i], u_prev + p.max_log_change));
      u_lower[i] = std::min(u_upper[i], std::max(u_min, u_prev - p.max_log_change));
    }
  double mean_volume = 0.0;
  for (double v : p.volume) mean_volume += v;
  mean_volume /= static_cast<double>(n);

  QpContext ctx{&p, &u_star, 1.0 / mean_volume, nullptr, nullptr};
  const auto N = static_cast<PetscInt>(n);

  // H = 2 scale (diag V + lambda L_A), L_A the face graph's Laplacian weighted by A_f.
  MatOwner H;
  std::vector<PetscInt> nnz(n, 1);
  if (p.lambda > 0.0)
    for (const auto& [i, j] : p.faces) {
      ++nnz[i];
      ++nnz[j];
    }
  check(MatCreateSeqAIJ(PETSC_COMM_SELF, N, N, 0, nnz.data(), &H.m), "MatCreateSeqAIJ");
  check(MatSetOption(H.m, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE), "MatSetOption");
  const double s2 = 2.0 * ctx.scale;
  for (std::size_t i = 0; i < n; ++i) {
    const auto row = static_cast<PetscInt>(i);
    check(MatSetValue(H.m, row, row, s2 * p.volume[i], ADD_VALUES), "MatSetValue");
  }
  if (p.lambda > 0.0)
    for (std::size_t k = 0; k < p.faces.size(); ++k) {
      const double a = s2 * p.lambda * face_weight(p, k);
      const PetscInt idx[2] = {static_cast<PetscInt>(p.faces[k].first),
                               static_cast<PetscInt>(p.faces[k].second)};
      const PetscScalar block[4] = {a, -a, -a, a};
      check(MatSetValues(H.m, 2, idx, 2, idx, block, ADD_VALUES), "MatSetValues");
    }
  check(MatAssemblyBegin(H.m, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(H.m, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  ctx.H = H.m;

  // b = 2 scale lambda L_A u* (the gradient of J at v = 0), and the bounds.
  VecOwner b, v, lo, hi;
  check(VecCreateSeq(PETSC_COMM_SELF, N, &b.v), "VecCreateSeq");
  check(VecDuplicate(b.v, &v.v), "VecDuplicate");
  check(VecDuplicate(b.v, &lo.v), "VecDuplicate");
  check(VecDuplicate(b.v, &hi.v), "VecDuplicate");
  {
    PetscScalar *bs, *ls, *us;
    check(VecGetArray(b.v, &bs), "VecGetArray");
    check(VecGetArray(lo.v, &ls), "VecGetArray");
    check(VecGetArray(hi.v, &us), "VecGetArray");
    for (std::size_t i = 0; i < n; ++i) {
      bs[i] = 0.0;
      ls[i] = u_lower[i] - u_star[i];
      us[i] = u_upper[i] - u_star[i];
    }
    for (std::size_t k = 0; k < p.faces.size(); ++k) {
      const auto [i, j] = p.faces[k];
      const double r = s2 * p.lambda * face_weight(p, k) * (u_star[i] - u_star[j]);
      bs[i] += r;
      bs[j] -= r;
    }
    check(VecRestoreArray(hi.v, &us), "VecRestoreArray");
    check(VecRestoreArray(lo.v, &ls), "VecRestoreArray");
    check(VecRestoreArray(b.v, &bs), "VecRestoreArray");
  }
  ctx.b = b.v;
  // The start: the unconstrained minimiser (the Helmholtz filter H v = -b, CG) projected onto
  // the bounds. From v = 0 (every leaf at its target) BNLS's active-set estimate frees leaves
  // a few layers at a time: 56 Newton steps (1.2 s) on the 316 x 316 lattice, against 21
  // (0.57 s) from the projected filter (36 CG iterations), which starts near the final
  // active set.
  int start_iterations = 0;
  check(VecSet(v.v, 0.0), "VecSet");
  if (p.lambda > 0.0 && !p.faces.empty()) {
    KSP filter = nullptr;
    VecOwner rhs;
    check(VecDuplicate(b.v, &rhs.v), "VecDuplicate");
    check(VecCopy(b.v, rhs.v), "VecCopy");
    check(VecScale(rhs.v, -1.0), "VecScale");
    check(KSPCreate(PETSC_COMM_SELF, &filter), "KSPCreate");
    const PetscErrorCode code = [&] {
      PetscCall(KSPSetOperators(filter, H.m, H.m));
      PetscCall(KSPSetType(filter, KSPCG));
      PC pc;
      PetscCall(KSPGetPC(filter, &pc));
      PetscCall(PCSetType(pc, PCJACOBI));  // H = 2 (diag V + lambda L) / mean V is diagonally dominant
      PetscCall(KSPSetTolerances(filter, 1e-6, PETSC_DEFAULT, PETSC_DEFAULT, 1000));
      PetscCall(KSPSetOptionsPrefix(filter, "h_field_start_"));
      PetscCall(KSPSetFromOptions(filter));
      PetscCall(KSPSolve(filter, rhs.v, v.v));
      PetscInt its;
      PetscCall(KSPGetIterationNumber(filter, &its));
      start_iterations = static_cast<int>(its);
      return PetscErrorCode(0);
    }();
    KSPDestroy(&filter);
    check(code, "the start's KSP");
  }
  check(VecPointwiseMin(v.v, v.v, hi.v), "VecPointwiseMin");
  check(VecPointwiseMax(v.v, v.v, lo.v), "VecPointwiseMax");
  report.start_ksp_iterations = start_iterations;

  // BNLS (bounded Newton line search): Newton steps on the variables its active-set estimate
  // leaves free, a Krylov solve with the exact, constant Hessian, projected onto the bounds.
  // Measured on the tests' problems with PETSc 3.18.5 (-h_field_tao_type picks another):
  //   bnls  3-6 iterations on 1200 leaves, 21 (0.57 s) on the 316 x 316 lattice;
  //   gpcg  24-64 iterations on 1200 leaves and the iteration limit (1000) at lambda = 30, its
  //         line search comparing values of J closer than J's round-off; 54 (4.7 s) on the
  //         lattice;
  //   bqpip a NaN error in TaoSolve on both, whose problems have leaves with h_target = h_min,
  //         the two bounds equal (not investigated further);
  //   blmvm a line-search failure.
  TaoOwner tao;
  check(TaoCreate(PETSC_COMM_SELF, &tao.t), "TaoCreate");
  check(TaoSetType(tao.t, TAOBNLS), "TaoSetType");
  check(TaoSetSolution(tao.t, v.v), "TaoSetSolution");
  check(TaoSetObjectiveAndGradient(tao.t, nullptr, objective_and_gradient, &ctx),
        "TaoSetObjectiveAndGradient");
  check(TaoSetHessian(tao.t, H.m, H.m, hessian, &ctx), "TaoSetHessian");
  check(TaoSetVariableBounds(tao.t, lo.v, hi.v), "TaoSetVariableBounds");
  // Only the absolute test, on the root mean square of the projected gradient: J can be 0 at
  // the solution (a uniform target), which makes a tolerance relative to J meaningless, and a
  // fixed 2-norm is out of reach on large grids: J grows like n, its round-off with it, and the
  // line search stalls once J's decrease drops below that (at ||PG|| ~ 1.3e-9 on 10^5 leaves).
  const double gatol = options.gradient_tolerance * std::sqrt(static_cast<double>(n));
  check(TaoSetTolerances(tao.t, gatol, 0.0, 0.0), "TaoSetTolerances");
  check(TaoSetMaximumIterations(tao.t, options.max_iterations), "TaoSetMaximumIterations");
  // Jacobi on the free set's Hessian instead of BNK's default LMVM preconditioner: on the
  // 316 x 316 lattice LMVM took ~6 s per Newton step, Jacobi ~25 ms (H is diagonally dominant).
  {
    KSP ksp;
    PC pc;
    check(TaoGetKSP(tao.t, &ksp), "TaoGetKSP");
    check(KSPGetPC(ksp, &pc), "KSPGetPC");
    check(PCSetType(pc, PCJACOBI), "PCSetType");
  }
  // Tunable from PETSc's options database under the prefix h_field_ (e.g.
  // -h_field_tao_monitor, -h_field_tao_type bqpip).
  check(TaoSetOptionsPrefix(tao.t, "h_field_"), "TaoSetOptionsPrefix");
  check(TaoSetFromOptions(tao.t), "TaoSetFromOptions");
  const char* type = nullptr;
  check(TaoGetType(tao.t, &type), "TaoGetType");
  report.solver = type;
  check(TaoSolve(tao.t), "TaoSolve");

  PetscInt its = 0, lits = 0;
  TaoConvergedReason reason;
  check(TaoGetIterationNumber(tao.t, &its), "TaoGetIterationNumber");
  check(TaoGetLinearSolveIterations(tao.t, &lits), "TaoGetLinearSolveIterations");
  check(TaoGetConvergedReason(tao.t, &reason), "TaoGetConvergedReason");
  report.tao_iterations = static_cast<int>(its);
  report.ksp_iterations = static_cast<int>(lits);
  report.tao_reason = static_cast<int>(reason);
  report.tao_reason_name = TaoConvergedReasons[reason];
  report.converged = reason > 0;

  // ln h, the bounds snapped exactly, and the projected gradient recomputed here.
  VecOwner grad;
  check(VecDuplicate(v.v, &grad.v), "VecDuplicate");
  PetscReal f = 0.0;
  check(objective_and_gradient(tao.t, v.v, &f, grad.v, &ctx), "the objective");
  report.u_qp.resize(n);
  const PetscScalar *x, *gs, *ls, *us;
  check(VecGetArrayRead(v.v, &x), "VecGetArrayRead");
  check(VecGetArrayRead(grad.v, &gs), "VecGetArrayRead");
  check(VecGetArrayRead(lo.v, &ls), "VecGetArrayRead");
  check(VecGetArrayRead(hi.v, &us), "VecGetArrayRead");
  double pg_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double pg = gs[i];
    if (x[i] >= us[i]) {
      report.u_qp[i] = u_upper[i];
      pg = std::max(pg, 0.0);  // at the upper bound only an increase is blocked
    } else if (x[i] <= ls[i]) {
      report.u_qp[i] = u_lower[i];
      pg = std::min(pg, 0.0);
    } else {
      report.u_qp[i] = std::clamp(x[i] + u_star[i], u_lower[i], u_upper[i]);
    }
    if (ls[i] >= us[i]) pg = 0.0;  // the two bounds coincide (a raised target, the cap)
    pg_max = std::max(pg_max, std::abs(pg));
  }
  check(VecRestoreArrayRead(hi.v, &us), "VecRestoreArrayRead");
  check(VecRestoreArrayRead(lo.v, &ls), "VecRestoreArrayRead");
  check(VecRestoreArrayRead(grad.v, &gs), "VecRestoreArrayRead");
  check(VecRestoreArrayRead(v.v, &x), "VecRestoreArrayRead");
  report.projected_gradient_max = pg_max;

  result.h.resize(n);
  for (std::size_t i = 0; i < n; ++i) result.h[i] = std::exp(report.u_qp[i]);
  report.qp_seconds = seconds_since(t0);
  report.total_seconds = report.qp_seconds;
  return result;
}

HFieldResult solve_h_field(const HFieldProblem& p, const HFieldOptions& options) {
  validate(p);
  ensure_petsc();  // PETSc's one-off initialisation is not the solve's cost
  const auto t0 = Clock::now();
  HFieldResult result = solve_h_field_qp(p, options);
  HFieldReport& report = result.report;
  const auto t1 = Clock::now();
  std::vector<double> u = report.u_qp;
  report.limited = limit_log_gradient(u, p.faces, p.g);
  report.limit_seconds = seconds_since(t1);
  // h = exp(u), kept exactly inside [h_min, h_target] (exp(ln x) may differ from x by an ulp);
  // a leaf left at its target gets its target exactly.
  const double u_min = std::log(p.h_min);
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double target = std::max(p.h_target[i], p.h_min);
    const double u_star = p.h_target[i] < p.h_min ? u_min : std::log(p.h_target[i]);
    result.h[i] = u[i] >= u_star ? target : std::clamp(std::exp(u[i]), p.h_min, target);
  }
  report.total_seconds = seconds_since(t0);
  return result;
}

}  // namespace ignis::coupling
