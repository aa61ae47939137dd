// `ignis sweep`: many runs of one deck with one key varied, run concurrently as child
// processes (each an `ignis run`, so a failing case cannot take the sweep down with it).
#pragma once
#include <string>
#include <vector>

namespace ignis {

struct SweepOptions {
  std::string deck;
  std::vector<std::string> sets;  // --set overrides applied to every case
  std::string out;                // the sweep's directory: sweep.csv, critical.json, cases
  int jobs = 1;                   // cases run at once
  // --critical: after the bisection, this many runs beside the bracket (half above it at
  // hi + 2k tol, which must pass, half below at lo - 2k tol, which must fail) check that
  // the outcome is monotonic in the key there.
  int check_points = 4;
};

// What the criterion of a critical-velocity search asks of one run.
enum class Criterion {
  detonates,  // f_d > 0: detonates within the pellet and the simulated time
  within_L0,  // f_d >= 1: detonates within L0 (L_run <= L0)
};
Criterion parse_criterion(const std::string& name);  // throws naming the choices
std::string criterion_name(Criterion c);

struct CaseResult {
  double value = 0;
  std::string dir;
  int exit_code = 0;
  std::string exit;
  bool has_reaction = false;
  double f_d = 0, max_F = 0, L_run_mm = -1, wall_s = 0;
  bool detonated = false;
};

// Runs the cases key = value for every value, `jobs` at a time; results in input order.
std::vector<CaseResult> run_cases(const SweepOptions& opt, const std::string& key,
                                  const std::vector<double>& values);

// --vary key=a:b:step. Writes sweep.csv; returns the exit code.
int sweep_vary(const SweepOptions& opt, const std::string& key, double a, double b, double step);

// --critical key=lo:hi: bisection (jobs points per round) until hi - lo <= tol. Writes
// sweep.csv and critical.json; returns the exit code.
int sweep_critical(const SweepOptions& opt, const std::string& key, double lo, double hi,
                   double tol, Criterion criterion);

}  // namespace ignis
