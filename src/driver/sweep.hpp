// `ignis sweep`: many runs of one deck with one key varied, run concurrently as child
// processes (each an `ignis run`, or a launcher such as srun starting one, so a failing case
// cannot take the sweep down with it).
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "src/deck/deck.hpp"

namespace ignis {

// A sweep's command line that cannot be run (a range that is not finite, a step of the
// wrong sign, too many cases, a tolerance below the doubles' spacing, a directory holding
// another sweep). A DeckError, so that main maps it to exit 64 with the other usage errors.
struct UsageError : deck::DeckError {
  using deck::DeckError::DeckError;
};

struct SweepOptions {
  std::string deck;
  std::vector<std::string> sets;  // --set overrides applied to every case
  std::string out;                // the sweep's directory: sweep.json, sweep.csv, critical.json, cases
  int jobs = 1;                   // cases run at once
  // --critical: after the bisection, this many runs beside the bracket (half above it at
  // hi + 2k tol, which must pass, half below at lo - 2k tol, which must fail) check that
  // the outcome is monotonic in the key there.
  int check_points = 4;
  // The directory holds a different sweep: remove its cases and start this one (without it
  // the sweep is refused).
  bool overwrite = false;
  // --launcher "PROGRAM ARGS...": every case's child is PROGRAM ARGS... IGNIS run ... (e.g.
  // srun -n 64 --exclusive: one MPI job step per case); empty: the case is `ignis run` itself.
  // The case's exit code is the launcher's (srun and mpirun return their ranks').
  std::vector<std::string> launcher;
};

// The most cases one --vary may run, and the most rounds one --critical may bisect.
constexpr long kMaxCases = 10000;
constexpr int kMaxRounds = 200;

// What the criterion of a critical-velocity search asks of one run.
enum class Criterion {
  detonates,  // f_d > 0: detonates within the pellet and the simulated time
  within_L0,  // f_d >= 1: detonates within L0 (L_run <= L0)
};
Criterion parse_criterion(const std::string& name);  // throws UsageError naming the choices
std::string criterion_name(Criterion c);

struct CaseResult {
  double value = 0;
  std::string dir;
  int exit_code = 0;
  std::string exit;
  bool finished = false;  // ended on its own, with a summary.json of this case's deck
  bool resumed = false;   // not run: an earlier sweep's finished run of the same deck
  bool has_reaction = false;
  double f_d = 0, max_F = 0, L_run_mm = -1, wall_s = 0;
  bool detonated = false;
};

// The values of --vary key=a:b:step: a, a + step, ... up to b. Throws UsageError unless a, b
// and step are finite, step is non-zero with the sign that goes from a towards b, the values
// are distinct doubles and there are at most kMaxCases of them.
std::vector<double> vary_values(const std::string& key, double a, double b, double step);

// Throws UsageError unless lo < hi are finite and tol is finite, positive and at least
// 64 ulp of the bracket's ends (64 DBL_EPSILON max(|lo|, |hi|)).
void check_critical_range(const std::string& key, double lo, double hi, double tol);

// The directory of case `index` (its place in the sweep) with the key at `value`: unique
// for every distinct value, which is written in full (its shortest exact form).
std::string case_dir_name(std::size_t index, const std::string& key, double value);

// --launcher's value split on whitespace; throws UsageError (naming --launcher) when it holds
// no word.
std::vector<std::string> parse_launcher(const std::string& text);

// The file the launcher's PROGRAM names: itself when it holds a '/', else the first match on
// PATH; "" when there is no launcher. Throws UsageError naming --launcher unless it is an
// executable regular file.
std::string resolve_launcher(const std::vector<std::string>& launcher);

// The command line of the child of one case: opt.launcher's words, then `IGNIS run DECK --out
// DIR --set ...`, where IGNIS is `ignis_exe` (the path of the ignis binary when a launcher
// starts it); `--overwrite` is passed when the case's directory exists already (it holds an
// unfinished or different run).
std::vector<std::string> case_argv(const SweepOptions& opt, const std::string& key, double value,
                                   const std::string& dir, bool dir_exists,
                                   const std::string& ignis_exe = "ignis");

// Thrown by run_cases when the sweep got SIGINT or SIGTERM, after its running cases were
// ended and waited for: `finished` holds the cases that finished (in input order).
struct SweepInterrupted : std::runtime_error {
  SweepInterrupted(int signal, std::vector<CaseResult> finished);
  int signal;
  std::vector<CaseResult> finished;
};

// Runs the cases key = value for every value, `jobs` at a time; results in input order.
// `first_index` numbers the cases' directories. A case whose directory holds a finished run
// of the same deck is not run again (resumed). On SIGINT or SIGTERM (see sweep_vary) the
// running cases are sent SIGTERM (with a launcher, the launcher's process, which forwards it
// to its ranks as srun and mpirun do) and waited for, and Interrupted is thrown.
std::vector<CaseResult> run_cases(const SweepOptions& opt, const std::string& key,
                                  const std::vector<double>& values, std::size_t first_index = 0);

// --vary key=a:b:step. The range, the launcher (resolve_launcher) and the deck are checked
// before any case runs. Writes sweep.json first, then sweep.csv; returns the exit code: 0
// every case ended ok, 2 some failed or the sweep was interrupted (SIGINT, SIGTERM: the
// running cases are ended, and sweep.csv has the cases that finished).
int sweep_vary(const SweepOptions& opt, const std::string& key, double a, double b, double step);

// --critical key=lo:hi: bisection (jobs points per round) until hi - lo <= tol. Checks as
// sweep_vary does before any case runs. Writes
// sweep.json, sweep.csv and critical.json; returns the exit code (2: interrupted, with
// critical.json of the bracket reached if lo and hi had both run).
int sweep_critical(const SweepOptions& opt, const std::string& key, double lo, double hi,
                   double tol, Criterion criterion);

}  // namespace ignis
