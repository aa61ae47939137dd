#include "coupling/h_field.hpp"

#include "coupling/petsc_context.hpp"
#include "parallel/comm.hpp"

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
struct ScatterOwner {
  VecScatter s = nullptr;
  ~ScatterOwner() { VecScatterDestroy(&s); }
};
struct IsOwner {
  IS is = nullptr;
  ~IsOwner() { ISDestroy(&is); }
};

// This rank's rows of the QP: a contiguous block of the leaves in their (curve) order, the
// same on every rank because every rank holds the whole problem.
struct Rows {
  std::size_t lo = 0, hi = 0;
  bool owns(std::size_t i) const { return i >= lo && i < hi; }
  PetscInt local() const { return static_cast<PetscInt>(hi - lo); }
};

Rows rows_of(std::size_t n, const parallel::Comm& comm) {
  const auto r = static_cast<std::size_t>(comm.rank()), s = static_cast<std::size_t>(comm.size());
  return {n * r / s, n * (r + 1) / s};
}

MPI_Comm petsc_comm(const parallel::Comm& comm) { return comm.distributed() ? comm.get() : PETSC_COMM_SELF; }

Vec new_vector(MPI_Comm c, const Rows& rows, std::size_t n) {
  Vec v = nullptr;
  check(VecCreate(c, &v), "VecCreate");
  check(VecSetSizes(v, rows.local(), static_cast<PetscInt>(n)), "VecSetSizes");
  check(VecSetType(v, VECSTANDARD), "VecSetType");
  return v;
}

// All of a distributed vector on every rank (the gather of the solution, once per solve).
std::vector<double> gathered(Vec v) {
  ScatterOwner to_all;
  VecOwner all;
  check(VecScatterCreateToAll(v, &to_all.s, &all.v), "VecScatterCreateToAll");
  check(VecScatterBegin(to_all.s, v, all.v, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin");
  check(VecScatterEnd(to_all.s, v, all.v, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd");
  PetscInt n = 0;
  check(VecGetSize(all.v, &n), "VecGetSize");
  const PetscScalar* x;
  check(VecGetArrayRead(all.v, &x), "VecGetArrayRead");
  std::vector<double> out(x, x + n);
  check(VecRestoreArrayRead(all.v, &x), "VecRestoreArrayRead");
  return out;
}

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
// J is summed as written, not as v H v / 2 + b v + c, whose terms are far larger than J near
// a smooth solution and would bury its decrease in their round-off.
struct QpContext {
  const HFieldProblem* p = nullptr;
  const std::vector<double>* u_star = nullptr;
  double scale = 1.0;  // 1 / mean V
  Mat H = nullptr;  // 2 scale (diag V + lambda L_A)
  Vec b = nullptr;  // 2 scale lambda L_A u*: the gradient at v = 0
  Rows rows;
  // The faces this rank sums (those whose first leaf it owns) and each leaf's place among
  // the values of v they read: on one rank v itself; over several, `near`, which `scatter`
  // fills with this rank's rows, then the other ranks' neighbours of them.
  const parallel::Comm* comm = nullptr;
  std::vector<std::size_t> faces_here;
  std::vector<PetscInt> place;
  VecScatter scatter = nullptr;
  Vec near = nullptr;
};

double face_weight(const HFieldProblem& p, std::size_t f) {
  return p.face_weight.empty() ? 1.0 : p.face_weight[f];
}

PetscErrorCode objective_and_gradient(Tao, Vec v, PetscReal* f, Vec grad, void* ctx_ptr) {
  PetscFunctionBeginUser;
  const auto& c = *static_cast<QpContext*>(ctx_ptr);
  const auto& p = *c.p;
  const auto& us = *c.u_star;
  Vec values = v;
  if (c.scatter) {
    PetscCall(VecScatterBegin(c.scatter, v, c.near, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(c.scatter, v, c.near, INSERT_VALUES, SCATTER_FORWARD));
    values = c.near;
  }
  const PetscScalar* x;
  PetscCall(VecGetArrayRead(values, &x));
  const auto at = [&](std::size_t i) { return x[c.place[i]]; };
  double sum = 0.0;
  for (std::size_t i = c.rows.lo; i < c.rows.hi; ++i) sum += p.volume[i] * at(i) * at(i);
  double smooth = 0.0;
  for (std::size_t k : c.faces_here) {
    const auto [i, j] = p.faces[k];
    const double jump = at(i) - at(j) + us[i] - us[j];
    smooth += face_weight(p, k) * jump * jump;
  }
  PetscCall(VecRestoreArrayRead(values, &x));
  *f = c.comm->sum(c.scale * (sum + p.lambda * smooth));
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

HFieldResult solve_h_field_qp(const HFieldProblem& p, const HFieldOptions& options, const parallel::Comm& comm) {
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

  const MPI_Comm pc = petsc_comm(comm);
  const Rows rows = rows_of(n, comm);
  QpContext ctx;
  ctx.p = &p;
  ctx.u_star = &u_star;
  ctx.scale = 1.0 / mean_volume;
  ctx.rows = rows;
  ctx.comm = &comm;
  const auto N = static_cast<PetscInt>(n);

  // H = 2 scale (diag V + lambda L_A), L_A the face graph's Laplacian weighted by A_f; each
  // rank sets its own rows only, so nothing is sent at assembly.
  MatOwner H;
  std::vector<PetscInt> d_nnz(rows.hi - rows.lo, 1), o_nnz(rows.hi - rows.lo, 0);
  const auto count_entry = [&](std::size_t row, std::size_t col) {
    if (!rows.owns(row)) return;
    ++(rows.owns(col) ? d_nnz : o_nnz)[row - rows.lo];
  };
  if (p.lambda > 0.0)
    for (const auto& [i, j] : p.faces) {
      count_entry(i, j);
      count_entry(j, i);
    }
  check(MatCreate(pc, &H.m), "MatCreate");
  check(MatSetSizes(H.m, rows.local(), rows.local(), N, N), "MatSetSizes");
  check(MatSetType(H.m, MATAIJ), "MatSetType");
  check(MatSeqAIJSetPreallocation(H.m, 0, d_nnz.data()), "MatSeqAIJSetPreallocation");
  check(MatMPIAIJSetPreallocation(H.m, 0, d_nnz.data(), 0, o_nnz.data()), "MatMPIAIJSetPreallocation");
  check(MatSetOption(H.m, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE), "MatSetOption");
  const double s2 = 2.0 * ctx.scale;
  for (std::size_t i = rows.lo; i < rows.hi; ++i) {
    const auto row = static_cast<PetscInt>(i);
    check(MatSetValue(H.m, row, row, s2 * p.volume[i], ADD_VALUES), "MatSetValue");
  }
  const auto add_face = [&](std::size_t row, std::size_t col, double a) {
    if (!rows.owns(row)) return;
    const auto r = static_cast<PetscInt>(row), c = static_cast<PetscInt>(col);
    check(MatSetValue(H.m, r, r, a, ADD_VALUES), "MatSetValue");
    check(MatSetValue(H.m, r, c, -a, ADD_VALUES), "MatSetValue");
  };
  if (p.lambda > 0.0)
    for (std::size_t k = 0; k < p.faces.size(); ++k) {
      const double a = s2 * p.lambda * face_weight(p, k);
      add_face(p.faces[k].first, p.faces[k].second, a);
      add_face(p.faces[k].second, p.faces[k].first, a);
    }
  check(MatAssemblyBegin(H.m, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(H.m, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  ctx.H = H.m;

  // b = 2 scale lambda L_A u* (the gradient of J at v = 0), and the bounds, on this rank's rows.
  VecOwner b, v, lo, hi;
  b.v = new_vector(pc, rows, n);
  check(VecDuplicate(b.v, &v.v), "VecDuplicate");
  check(VecDuplicate(b.v, &lo.v), "VecDuplicate");
  check(VecDuplicate(b.v, &hi.v), "VecDuplicate");
  {
    PetscScalar *bs, *ls, *us;
    check(VecGetArray(b.v, &bs), "VecGetArray");
    check(VecGetArray(lo.v, &ls), "VecGetArray");
    check(VecGetArray(hi.v, &us), "VecGetArray");
    for (std::size_t i = rows.lo; i < rows.hi; ++i) {
      bs[i - rows.lo] = 0.0;
      ls[i - rows.lo] = u_lower[i] - u_star[i];
      us[i - rows.lo] = u_upper[i] - u_star[i];
    }
    for (std::size_t k = 0; k < p.faces.size(); ++k) {
      const auto [i, j] = p.faces[k];
      const double r = s2 * p.lambda * face_weight(p, k) * (u_star[i] - u_star[j]);
      if (rows.owns(i)) bs[i - rows.lo] += r;
      if (rows.owns(j)) bs[j - rows.lo] -= r;
    }
    check(VecRestoreArray(hi.v, &us), "VecRestoreArray");
    check(VecRestoreArray(lo.v, &ls), "VecRestoreArray");
    check(VecRestoreArray(b.v, &bs), "VecRestoreArray");
  }
  ctx.b = b.v;

  // The objective's faces and the values of v they need: on one rank all of them, in v
  // itself; over several, this rank's rows and their neighbours on other ranks, gathered.
  ctx.place.assign(n, -1);
  std::vector<PetscInt> needed;
  for (std::size_t i = rows.lo; i < rows.hi; ++i) {
    ctx.place[i] = static_cast<PetscInt>(needed.size());
    needed.push_back(static_cast<PetscInt>(i));
  }
  for (std::size_t k = 0; k < p.faces.size(); ++k) {
    const auto [i, j] = p.faces[k];
    if (!rows.owns(i)) continue;
    ctx.faces_here.push_back(k);
    if (ctx.place[j] < 0) {
      ctx.place[j] = static_cast<PetscInt>(needed.size());
      needed.push_back(static_cast<PetscInt>(j));
    }
  }
  ScatterOwner scatter;
  VecOwner near;
  if (comm.distributed()) {
    IsOwner is;
    check(ISCreateGeneral(PETSC_COMM_SELF, static_cast<PetscInt>(needed.size()), needed.data(), PETSC_COPY_VALUES,
                          &is.is),
          "ISCreateGeneral");
    check(VecCreateSeq(PETSC_COMM_SELF, static_cast<PetscInt>(needed.size()), &near.v), "VecCreateSeq");
    check(VecScatterCreate(v.v, is.is, near.v, nullptr, &scatter.s), "VecScatterCreate");
    ctx.scatter = scatter.s;
    ctx.near = near.v;
  }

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
    check(KSPCreate(pc, &filter), "KSPCreate");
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
  check(TaoCreate(pc, &tao.t), "TaoCreate");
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

  // ln h, the bounds snapped exactly, and the projected gradient recomputed here, on every
  // rank from the whole of v and of the gradient.
  VecOwner grad;
  check(VecDuplicate(v.v, &grad.v), "VecDuplicate");
  PetscReal f = 0.0;
  check(objective_and_gradient(tao.t, v.v, &f, grad.v, &ctx), "the objective");
  const std::vector<double> x = gathered(v.v), gs = gathered(grad.v);
  report.u_qp.resize(n);
  double pg_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ls = u_lower[i] - u_star[i], us = u_upper[i] - u_star[i];  // as lo and hi hold them
    double pg = gs[i];
    if (x[i] >= us) {
      report.u_qp[i] = u_upper[i];
      pg = std::max(pg, 0.0);  // at the upper bound only an increase is blocked
    } else if (x[i] <= ls) {
      report.u_qp[i] = u_lower[i];
      pg = std::min(pg, 0.0);
    } else {
      report.u_qp[i] = std::clamp(x[i] + u_star[i], u_lower[i], u_upper[i]);
    }
    if (ls >= us) pg = 0.0;  // the two bounds coincide (a raised target, the cap)
    pg_max = std::max(pg_max, std::abs(pg));
  }
  report.projected_gradient_max = pg_max;
  report.objective = f;

  result.h.resize(n);
  for (std::size_t i = 0; i < n; ++i) result.h[i] = std::exp(report.u_qp[i]);
  report.qp_seconds = seconds_since(t0);
  report.total_seconds = report.qp_seconds;
  return result;
}

HFieldResult solve_h_field(const HFieldProblem& p, const HFieldOptions& options, const parallel::Comm& comm) {
  validate(p);
  ensure_petsc();  // PETSc's one-off initialisation is not the solve's cost
  const auto t0 = Clock::now();
  HFieldResult result = solve_h_field_qp(p, options, comm);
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
