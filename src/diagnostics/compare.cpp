#include "src/diagnostics/compare.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace ignis::diagnostics {
namespace {

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

std::string_view trim(std::string_view s) {
  const auto ws = " \t\r";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  for (std::size_t pos = 0;;) {
    const auto comma = line.find(',', pos);
    out.push_back(trim(line.substr(pos, comma - pos)));
    if (comma == std::string_view::npos) return out;
    pos = comma + 1;
  }
}

// The whole field must be a number: "1.5x" is an error, not 1.5.
bool parse_double(std::string_view s, double& v) {
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size();
}

std::string gauge_label(const std::string& name) { return "gauge '" + name + "'"; }

const std::vector<double>& column(const GaugeTable& table, const std::string& name,
                                  const char* which) {
  const auto it = std::find(table.names.begin(), table.names.end(), name);
  if (it == table.names.end())
    throw std::runtime_error(gauge_label(name) + " missing from the " + which + " run");
  return table.P[static_cast<std::size_t>(it - table.names.begin())];
}

double arrival_or_throw(const std::vector<double>& t, const std::vector<double>& P,
                        double P_trig, const std::string& name, const char* which) {
  const double ta = arrival_time(t, P, P_trig);
  if (ta < 0) {
    std::ostringstream msg;
    msg << gauge_label(name) << " of the " << which << " run never reaches P_trig = " << P_trig
        << " GPa";
    throw std::runtime_error(msg.str());
  }
  return ta;
}

// The largest sample, NaN (outside the domain) left out; -infinity when there is none.
double peak_of(const std::vector<double>& P) {
  double m = -std::numeric_limits<double>::infinity();
  for (double x : P)
    if (x > m) m = x;
  return m;
}

GaugeError compare_gauge(const std::string& name, const std::vector<double>& t_test,
                         const std::vector<double>& P_test, double peak_test,
                         const std::vector<double>& t_ref, const std::vector<double>& P_ref,
                         double peak_ref, const CompareOptions& opt) {
  if (P_test.size() != t_test.size() || P_ref.size() != t_ref.size())
    throw std::runtime_error(gauge_label(name) + ": pressure and time series differ in length");
  GaugeError g;
  g.name = name;
  g.t_test = arrival_or_throw(t_test, P_test, opt.P_trig, name, "test");
  g.t_ref = arrival_or_throw(t_ref, P_ref, opt.P_trig, name, "reference");
  g.dt = std::abs(g.t_test - g.t_ref);  // Eq. 3.4

  // Eq. 3.2 over the test run's own samples in [t_s, t_end]; the reference is resampled.
  double num = 0, den = 0;
  for (std::size_t k = 0; k < t_test.size(); ++k) {
    if (t_test[k] < g.t_test || t_test[k] > opt.t_end || std::isnan(P_test[k])) continue;
    const double r = interpolate(t_ref, P_ref, t_test[k]);
    if (std::isnan(r)) continue;  // samples where either gauge was outside its domain
    num += (r - P_test[k]) * (r - P_test[k]);
    den += r * r;
  }
  // An empty window or an all-zero reference would make e_a 0/0; failing beats a silent 0.
  if (den == 0) {
    std::ostringstream msg;
    msg << gauge_label(name) << ": no nonzero reference pressure at test samples in ["
        << g.t_test << ", " << opt.t_end << "] us";
    throw std::runtime_error(msg.str());
  }
  g.e_a = std::sqrt(num / den);

  // Eq. 3.3; the reference reached P_trig, so its peak is positive when P_trig is.
  g.P_max_test = std::max(peak_test, peak_of(P_test));
  g.P_max_ref = std::max(peak_ref, peak_of(P_ref));
  g.e_M = std::abs(g.P_max_ref - g.P_max_test) / g.P_max_ref;
  return g;
}

double mean(const std::vector<GaugeError>& gs, double GaugeError::*field) {
  double s = 0;
  for (const auto& g : gs) s += g.*field;
  return s / static_cast<double>(gs.size());
}

double max_of(const std::vector<RunError>& runs, double RunError::*field) {
  double m = 0;
  for (const auto& r : runs) m = std::max(m, r.*field);
  return m;
}

}  // namespace

GaugeTable read_gauges_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot open file");

  GaugeTable table;
  std::string line;
  std::size_t lineno = 0;
  if (!std::getline(in, line)) fail(path, 1, "empty file, expected header t_us,P_<pos>mm,...");
  ++lineno;
  const auto header = split(line);
  if (header.empty() || header[0] != "t_us")
    fail(path, lineno, "header must start with t_us");
  for (std::size_t c = 1; c < header.size(); ++c) {
    const std::string_view h = header[c];
    if (h.size() <= 4 || !h.starts_with("P_") || !h.ends_with("mm"))
      fail(path, lineno, "column " + std::to_string(c + 1) + " '" + std::string(h) +
                             "' is not of the form P_<pos>mm");
    std::string name(h.substr(2, h.size() - 4));
    if (std::find(table.names.begin(), table.names.end(), name) != table.names.end())
      fail(path, lineno, "duplicate gauge '" + name + "'");
    table.names.push_back(std::move(name));
  }
  table.P.resize(table.names.size());

  while (std::getline(in, line)) {
    ++lineno;
    if (trim(line).empty()) continue;  // tolerate a trailing blank line
    const auto fields = split(line);
    if (fields.size() != header.size())
      fail(path, lineno, "expected " + std::to_string(header.size()) + " columns, got " +
                             std::to_string(fields.size()));
    std::vector<double> row(fields.size());
    for (std::size_t c = 0; c < fields.size(); ++c)
      if (!parse_double(fields[c], row[c]))
        fail(path, lineno, "'" + std::string(fields[c]) + "' is not a number");
    // interpolate() and arrival_time() rely on sorted times.
    if (!table.t.empty() && row[0] < table.t.back()) fail(path, lineno, "time decreases");
    table.t.push_back(row[0]);
    for (std::size_t g = 0; g < table.names.size(); ++g) table.P[g].push_back(row[g + 1]);
  }
  return table;
}

GaugeTable read_run_gauges(const std::string& dir) {
  GaugeTable table = read_gauges_csv(dir + "/gauges.csv");
  const std::string max_path = dir + "/gauges_max.csv";
  if (!std::ifstream(max_path)) return table;
  const GaugeTable maxima = read_gauges_csv(max_path);
  if (maxima.names != table.names)
    fail(max_path, 1, "its gauges differ from those of gauges.csv");
  for (const auto& col : maxima.P) {
    double m = -std::numeric_limits<double>::infinity();
    for (double x : col)
      if (!std::isnan(x)) m = std::max(m, x);
    table.peak.push_back(m);
  }
  return table;
}

double arrival_time(const std::vector<double>& t, const std::vector<double>& P, double P_trig) {
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!(P[k] >= P_trig)) continue;  // NaN: the gauge's material was not in the domain
    // Already shocked at the first sample (or the first in the domain): nothing to interpolate.
    if (k == 0 || std::isnan(P[k - 1])) return t[k];
    // P[k-1] < P_trig <= P[k], so the denominator is positive.
    const double f = (P_trig - P[k - 1]) / (P[k] - P[k - 1]);
    return t[k - 1] + f * (t[k] - t[k - 1]);
  }
  return -1;
}

double interpolate(const std::vector<double>& t, const std::vector<double>& P, double at) {
  if (t.empty()) throw std::invalid_argument("interpolate: empty series");
  if (at <= t.front()) return P.front();
  if (at >= t.back()) return P.back();
  // t[i-1] <= at < t[i], so t[i] > t[i-1] even when times repeat.
  const auto i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), at) - t.begin());
  const double f = (at - t[i - 1]) / (t[i] - t[i - 1]);
  return P[i - 1] + f * (P[i] - P[i - 1]);
}

RunError compare_runs(const GaugeTable& test, const GaugeTable& ref, const CompareOptions& opt) {
  for (const auto& name : ref.names) column(test, name, "test");  // throws on a missing gauge
  RunError run;
  constexpr double none = -std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < test.names.size(); ++g) {
    const auto& name = test.names[g];
    const auto r = static_cast<std::size_t>(
        std::find(ref.names.begin(), ref.names.end(), name) - ref.names.begin());
    run.gauges.push_back(compare_gauge(name, test.t, test.P[g],
                                       test.peak.empty() ? none : test.peak[g], ref.t,
                                       column(ref, name, "reference"),
                                       ref.peak.empty() || r >= ref.peak.size() ? none : ref.peak[r],
                                       opt));
  }
  if (run.gauges.empty()) throw std::runtime_error("compare_runs: no gauges");
  run.E_a = mean(run.gauges, &GaugeError::e_a);      // Eq. 3.5
  run.E_M = mean(run.gauges, &GaugeError::e_M);      // Eq. 3.6
  run.Delta_T = mean(run.gauges, &GaugeError::dt);   // Eq. 3.7
  return run;
}

GaugeTable filter_post_shock(const GaugeTable& table, double window, double P_trig) {
  GaugeTable out = table;
  if (window <= 0) return out;
  const auto& t = table.t;
  for (std::size_t g = 0; g < table.P.size(); ++g) {
    const auto& P = table.P[g];
    const double arrival = arrival_time(t, P, P_trig);
    if (arrival < 0) continue;  // nothing arrived: nothing to filter
    // Prefix sums make each window's mean O(1); the window is clipped at the arrival.
    std::vector<double> prefix(P.size() + 1, 0.0);
    for (std::size_t k = 0; k < P.size(); ++k) prefix[k + 1] = prefix[k] + P[k];
    for (std::size_t k = 0; k < P.size(); ++k) {
      if (t[k] <= arrival + 0.5 * window) continue;
      const auto lo = std::lower_bound(t.begin(), t.end(), std::max(arrival, t[k] - 0.5 * window));
      const auto hi = std::upper_bound(t.begin(), t.end(), t[k] + 0.5 * window);
      const auto a = static_cast<std::size_t>(lo - t.begin());
      const auto b = static_cast<std::size_t>(hi - t.begin());
      out.P[g][k] = (prefix[b] - prefix[a]) / static_cast<double>(b - a);
    }
  }
  return out;
}

std::vector<double> combined_error(const std::vector<RunError>& runs) {
  const double max_a = max_of(runs, &RunError::E_a);
  const double max_M = max_of(runs, &RunError::E_M);
  const double max_T = max_of(runs, &RunError::Delta_T);
  // A zero maximum means every run is exact in that indicator: its term contributes nothing.
  const auto norm = [](double v, double m) { return m > 0 ? v / m : 0.0; };
  std::vector<double> e_S;
  e_S.reserve(runs.size());
  for (const auto& r : runs) {
    const double a = norm(r.E_a, max_a), M = norm(r.E_M, max_M), T = norm(r.Delta_T, max_T);
    e_S.push_back((a + M + T) * std::max({a, M, T}));  // Eq. 3.11
  }
  return e_S;
}

}  // namespace ignis::diagnostics
