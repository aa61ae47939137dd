// The report's gauge error indicators (section 3.1.3, Eqs. 3.1-3.11).
#pragma once
#include <string>
#include <vector>

namespace ignis::diagnostics {

// A gauge record: times (us) and one pressure column (GPa) per gauge.
struct GaugeTable {
  std::vector<double> t;
  std::vector<std::string> names;           // column names without "P_" and "mm", e.g. "0.02"
  std::vector<std::vector<double>> P;       // P[gauge][sample]
  // Each gauge's largest pressure over the run when it is known beyond the samples (a run's
  // gauges_max.csv); empty: the samples' largest.
  std::vector<double> peak;
};

// Reads gauges.csv (header t_us,P_<pos>mm,...). Throws std::runtime_error naming the file
// and line on a malformed table.
GaugeTable read_gauges_csv(const std::string& path);

// A run directory's gauges.csv, with the peaks of its gauges_max.csv where it has one (the
// largest reading between samples: e_M then sees a spike the samples step over).
GaugeTable read_run_gauges(const std::string& dir);

struct CompareOptions {
  double P_trig = 1.0;  // GPa: a shock has arrived where P first reaches this (Eq. 3.1)
  double t_end = 0.4;   // us: end of the window of e_{s,a} (Eq. 3.2)
};

struct GaugeError {
  std::string name;
  double e_a = 0;      // Eq. 3.2
  double e_M = 0;      // Eq. 3.3
  double dt = 0;       // Eq. 3.4 (us)
  double t_test = 0, t_ref = 0;  // arrival times (us)
  double P_max_test = 0, P_max_ref = 0;
};

struct RunError {
  std::vector<GaugeError> gauges;
  double E_a = 0, E_M = 0, Delta_T = 0;  // Eqs. 3.5-3.7
};

// The first time P reaches P_trig (Eq. 3.1), interpolated linearly between samples;
// a negative value when it never does.
double arrival_time(const std::vector<double>& t, const std::vector<double>& P, double P_trig);

// Linear interpolation of the reference at time t (the reference is resampled onto the
// test run's times; outside its range the end values hold).
double interpolate(const std::vector<double>& t, const std::vector<double>& P, double at);

// The report filters its reference after the shock (section 3.1.1) to remove the ringing
// of its low-dissipation run. This does the same with a centred moving average over
// `window` (us), applied to each sample later than the gauge's arrival time plus half a
// window and averaging only samples after the arrival, so the front itself stays sharp.
GaugeTable filter_post_shock(const GaugeTable& table, double window, double P_trig);

// Error indicators of a test run against a reference; gauges are matched by name, and a
// gauge missing from either table is an error naming it.
RunError compare_runs(const GaugeTable& test, const GaugeTable& ref, const CompareOptions& opt);

// e_S (Eqs. 3.8-3.11) of each run of a set, normalised by the set's maxima.
std::vector<double> combined_error(const std::vector<RunError>& runs);

}  // namespace ignis::diagnostics
