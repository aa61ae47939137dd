// The smoothing-length solve (coupling/h_field) on an n x n lattice of leaves with a curved
// band of fine targets, as the lattice test of tests/h_field_test.cpp: wall time per solve and
// TAO's iterations, for n = 100, 316 and 1000 (10^4, 10^5 and 10^6 leaves). Under mpirun the
// solve runs over the launched ranks (every rank holds the problem, as in a distributed run)
// and the first rank reports; the iterations are fixed, so that every rank runs as many
// solves (a collective call).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string_view>
#include <vector>

#include "coupling/h_field.hpp"
#include "coupling/petsc_context.hpp"
#include "parallel/session.hpp"

namespace {

ignis::coupling::HFieldProblem lattice_problem(std::size_t side) {
  ignis::coupling::HFieldProblem p;
  const std::size_t n = side * side;
  p.volume.assign(n, 1.0);
  p.h_target.assign(n, 8e-5);
  p.h_min = 1e-5;
  p.lambda = 4.0;
  p.g = 1.25;
  const double scale = static_cast<double>(side) / 316.0;  // the band as in the test, scaled
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i % side), y = static_cast<double>(i / side);
    const double r = std::hypot(x - 40.0 * scale, y - 40.0 * scale);
    if (std::abs(r - 200.0 * scale) < 3.0 * scale) p.h_target[i] = 1e-5;
    else if (std::abs(r - 200.0 * scale) < 12.0 * scale) p.h_target[i] = 2e-5;
  }
  for (std::size_t y = 0; y < side; ++y)
    for (std::size_t x = 0; x < side; ++x) {
      if (x + 1 < side) p.faces.emplace_back(y * side + x, y * side + x + 1);
      if (y + 1 < side) p.faces.emplace_back(y * side + x, (y + 1) * side + x);
    }
  return p;
}

void BM_HField(benchmark::State& state) {
  ignis::coupling::ensure_petsc();  // its one-off start is not a solve's cost
  const auto p = lattice_problem(static_cast<std::size_t>(state.range(0)));
  ignis::coupling::HFieldReport report;
  for (auto _ : state) {
    auto r = ignis::coupling::solve_h_field(p, {}, ignis::parallel::launched_world());
    benchmark::DoNotOptimize(r.h.data());
    report = r.report;
  }
  state.counters["leaves"] = static_cast<double>(p.volume.size());
  state.counters["ranks"] = ignis::parallel::launched_world().size();
  state.counters["tao_its"] = report.tao_iterations;
  state.counters["ksp_its"] = report.ksp_iterations;
  state.counters["converged"] = report.converged ? 1 : 0;
  state.counters["qp_s"] = report.qp_seconds;
  state.counters["limit_s"] = report.limit_seconds;
}
BENCHMARK(BM_HField)
    ->Arg(100)
    ->Arg(316)
    ->Arg(1000)
    ->Iterations(3)
    ->Repetitions(3)
    ->ReportAggregatesOnly()
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The other ranks run the same solves and print nothing.
class Silent : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>&) override {}
};

}  // namespace

int main(int argc, char** argv) {
  const ignis::parallel::Comm world = ignis::parallel::launched_world();
  // Only the first rank writes --benchmark_out's file: the others drop the flag.
  std::vector<char*> args(argv, argv + argc);
  if (!world.root())
    args.erase(std::remove_if(args.begin() + 1, args.end(),
                              [](const char* a) { return std::string_view(a).rfind("--benchmark_out", 0) == 0; }),
               args.end());
  int n = static_cast<int>(args.size());
  args.push_back(nullptr);
  benchmark::Initialize(&n, args.data());
  if (world.root()) {
    benchmark::RunSpecifiedBenchmarks();
  } else {
    Silent silent;
    benchmark::RunSpecifiedBenchmarks(&silent);
  }
  benchmark::Shutdown();
}
