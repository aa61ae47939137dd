// Gauge error indicators (report section 3.1.3) against values derived by hand.
#include "src/diagnostics/compare.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

namespace ignis::diagnostics {
namespace {

std::vector<double> grid(double step, int n) {
  std::vector<double> t(n + 1);
  for (int k = 0; k <= n; ++k) t[k] = k * step;  // k*step, not accumulated: no drift
  return t;
}

std::vector<double> sample(const std::vector<double>& t, const std::function<double(double)>& f) {
  std::vector<double> P(t.size());
  std::transform(t.begin(), t.end(), P.begin(), f);
  return P;
}

// A shock smeared over a linear ramp [t0, t0 + w] up to Pmax. Linear interpolation is exact
// wherever the two bracketing samples lie on the ramp, so arrival times are known exactly.
std::function<double(double)> ramp(double t0, double w, double Pmax) {
  return [=](double t) { return Pmax * std::clamp((t - t0) / w, 0.0, 1.0); };
}

GaugeTable table(std::vector<double> t, std::vector<std::string> names,
                 std::vector<std::vector<double>> P) {
  return GaugeTable{std::move(t), std::move(names), std::move(P)};
}

// Expects f() to throw std::runtime_error whose message contains every one of parts.
void expect_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

TEST(ArrivalTime, InterpolatesNeverAndFirstSample) {
  const std::vector<double> t{0.0, 1.0, 2.0, 3.0};
  // Crossing of 2 between P = 1 at t = 1 and P = 5 at t = 2: 1 + (2-1)/(5-1) = 1.25, exact in
  // binary, hence EXPECT_EQ.
  EXPECT_EQ(arrival_time(t, {0, 1, 5, 5}, 2.0), 1.25);
  EXPECT_EQ(arrival_time(t, {0, 1, 5, 5}, 5.0), 2.0);  // reaching P_trig counts (>=)
  EXPECT_EQ(arrival_time(t, {0, 1, 5, 5}, 6.0), -1.0);
  EXPECT_EQ(arrival_time(t, {3, 1, 5, 5}, 2.0), 0.0);  // shocked from the first sample
}

TEST(Interpolate, LinearInsideClampedOutside) {
  const std::vector<double> t{0.0, 1.0, 3.0}, P{2.0, 4.0, 0.0};
  // All values are dyadic rationals, so the arithmetic is exact: EXPECT_EQ.
  EXPECT_EQ(interpolate(t, P, 0.5), 3.0);
  EXPECT_EQ(interpolate(t, P, 2.5), 1.0);
  EXPECT_EQ(interpolate(t, P, 1.0), 4.0);
  EXPECT_EQ(interpolate(t, P, -7.0), 2.0);
  EXPECT_EQ(interpolate(t, P, 9.0), 0.0);
}

TEST(CompareRuns, ShiftedRampGivesSubSampleDelay) {
  // Reference sampled every 0.004 us, test every 0.01 us: the runs need not share sampling.
  // P_trig = 5 is the ramp's midpoint, so both crossings lie 0.05 us into the ramp with both
  // bracketing samples on it: t_ref = 0.25, t_test = 0.2537, dt = 0.0037 (0.37 of a sample).
  const double shift = 0.0037;
  const auto tr = grid(0.004, 250), tt = grid(0.01, 100);
  const auto ref = table(tr, {"0.02"}, {sample(tr, ramp(0.2, 0.1, 10.0))});
  const auto test = table(tt, {"0.02"}, {sample(tt, ramp(0.2 + shift, 0.1, 10.0))});
  const auto r = compare_runs(test, ref, {.P_trig = 5.0, .t_end = 0.4});
  ASSERT_EQ(r.gauges.size(), 1u);
  // Inputs carry ~1e-16 relative rounding and the ramp slope is 100 GPa/us, so the times are
  // good to ~1e-15 us; 1e-12 is still 1e-10 of a sample, far too tight for a snapped answer.
  EXPECT_NEAR(r.gauges[0].t_ref, 0.25, 1e-12);
  EXPECT_NEAR(r.gauges[0].t_test, 0.25 + shift, 1e-12);
  EXPECT_NEAR(r.gauges[0].dt, shift, 1e-12);
  EXPECT_NEAR(r.Delta_T, shift, 1e-12);
  // Same plateau: no peak error. 10 * clamp(...) = 10 exactly on the plateau.
  EXPECT_EQ(r.E_M, 0.0);
}

TEST(CompareRuns, ScaledSeriesGivesScaleError) {
  const auto t = grid(0.01, 100);
  const auto P = sample(t, ramp(0.2, 0.1, 8.0));
  std::vector<double> P_scaled(P);
  for (auto& p : P_scaled) p *= 1.25;
  const auto r = compare_runs(table(t, {"0.3"}, {P_scaled}), table(t, {"0.3"}, {P}), {});
  // Peaks 8 and 1.25*8 = 10 are exact, and |8 - 10|/8 = 0.25 is exact: EXPECT_EQ.
  EXPECT_EQ(r.gauges[0].P_max_ref, 8.0);
  EXPECT_EQ(r.gauges[0].P_max_test, 10.0);
  EXPECT_EQ(r.gauges[0].e_M, 0.25);
  // Every sample in the window satisfies test = 1.25 ref, so e_a = 0.25 in exact arithmetic;
  // 1.25*P - P rounds by ~1 ulp per sample, hence 1e-14.
  EXPECT_NEAR(r.gauges[0].e_a, 0.25, 1e-14);
}

TEST(CompareRuns, ConstantOffsetGivesOffsetOverLevelAndMeans) {
  // Reference: a step 0 -> L = 4 at sample 50 (t = 0.5). Test gauge "a": ref + 0.5, and 100
  // after t_end = 0.755 (between samples 75 and 76, so inclusiveness of the end is moot).
  // Test gauge "b": ref + 0.25. With P_trig = 1 the crossings are, with t49 = 0.49:
  //   ref   0.49 + (1 - 0)/4 * 0.01    = 0.4925
  //   a     0.49 + (1 - 0.5)/4 * 0.01  = 0.49125   -> dt = 0.00125
  //   b     0.49 + (1 - 0.25)/4 * 0.01 = 0.491875  -> dt = 0.000625
  // All fall between samples 49 and 50, so the window is samples 50..75 where ref = 4:
  //   e_a(a) = sqrt(26 * 0.5^2 / (26 * 16)) = 0.125,  e_a(b) = 0.25/4 = 0.0625.
  // Sample 49 (test = offset, ref = 0) must be excluded, else e_a would differ.
  // Peaks over the whole series: e_M(a) = |4 - 100|/4 = 24, e_M(b) = 0.25/4 = 0.0625.
  const auto t = grid(0.01, 100);
  std::vector<double> ref(t.size()), a(t.size()), b(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    ref[k] = k >= 50 ? 4.0 : 0.0;
    a[k] = k >= 76 ? 100.0 : ref[k] + 0.5;
    b[k] = ref[k] + 0.25;
  }
  const auto r = compare_runs(table(t, {"a", "b"}, {a, b}), table(t, {"b", "a"}, {ref, ref}),
                              {.P_trig = 1.0, .t_end = 0.755});
  ASSERT_EQ(r.gauges.size(), 2u);
  EXPECT_EQ(r.gauges[0].name, "a");
  // The pressures and sums are exact in binary (dyadic values), so e_a and e_M are exact up to
  // the final sqrt, which is correctly rounded: 1e-15 allows only last-bit differences.
  EXPECT_NEAR(r.gauges[0].e_a, 0.125, 1e-15);
  EXPECT_NEAR(r.gauges[1].e_a, 0.0625, 1e-15);
  EXPECT_NEAR(r.gauges[0].e_M, 24.0, 1e-15);
  EXPECT_NEAR(r.gauges[1].e_M, 0.0625, 1e-15);
  // Times involve 0.49 and 0.01, not exact in binary: a few ulps of 0.5, so 1e-12.
  EXPECT_NEAR(r.gauges[0].dt, 0.00125, 1e-12);
  EXPECT_NEAR(r.gauges[1].dt, 0.000625, 1e-12);
  // Eqs. 3.5-3.7: plain means over the two gauges.
  EXPECT_NEAR(r.E_a, 0.09375, 1e-15);
  EXPECT_NEAR(r.E_M, 12.03125, 1e-14);
  EXPECT_NEAR(r.Delta_T, 0.0009375, 1e-12);
}

TEST(CompareRuns, IdenticalRunsGiveZero) {
  const auto t = grid(0.01, 100);
  const auto run = table(t, {"0.02", "0.7"},
                         {sample(t, ramp(0.1, 0.05, 12.0)), sample(t, ramp(0.3, 0.1, 6.0))});
  const auto r = compare_runs(run, run, {});
  // Identical inputs go through identical operations: the differences are exactly zero.
  EXPECT_EQ(r.E_a, 0.0);
  EXPECT_EQ(r.E_M, 0.0);
  EXPECT_EQ(r.Delta_T, 0.0);
}

TEST(CompareRuns, MissingGaugeAndNoArrivalThrowNamingTheGauge) {
  const auto t = grid(0.01, 100);
  const auto P = sample(t, ramp(0.2, 0.1, 3.0));
  const auto both = table(t, {"0.02", "0.3"}, {P, P});
  const auto one = table(t, {"0.02"}, {P});
  expect_error([&] { compare_runs(one, both, {}); }, {"0.3", "missing"});
  expect_error([&] { compare_runs(both, one, {}); }, {"0.3", "missing"});
  // Peak 3 < P_trig = 3.5: the shock never arrives.
  expect_error([&] { compare_runs(one, one, {.P_trig = 3.5}); }, {"0.02", "P_trig", "3.5"});
}

RunError run_error(double E_a, double E_M, double Delta_T) {
  RunError r;
  r.E_a = E_a;
  r.E_M = E_M;
  r.Delta_T = Delta_T;
  return r;
}

TEST(CombinedError, ThreeRunsByHand) {
  // Maxima: E_a 0.2, E_M 0.4, Delta_T 0.004. Normalised (e_a, e_M, dt) and e_S:
  //   run 0: (0.5,  1,    0.5 ) -> 2.0  * 1   = 2.0
  //   run 1: (1,    0.25, 1   ) -> 2.25 * 1   = 2.25
  //   run 2: (0.25, 0.5,  0.25) -> 1.0  * 0.5 = 0.5
  const auto e = combined_error(
      {run_error(0.1, 0.4, 0.002), run_error(0.2, 0.1, 0.004), run_error(0.05, 0.2, 0.001)});
  ASSERT_EQ(e.size(), 3u);
  // Three divisions, a sum and a product of values near 1: a few ulps, so 1e-14.
  EXPECT_NEAR(e[0], 2.0, 1e-14);
  EXPECT_NEAR(e[1], 2.25, 1e-14);
  EXPECT_NEAR(e[2], 0.5, 1e-14);
}

TEST(CombinedError, ZeroMaximumDropsThatTerm) {
  // Delta_T is 0 in every run, so its normalised term is 0 rather than 0/0:
  //   run 0: (0.5, 1, 0) -> 1.5 * 1 = 1.5;  run 1: (1, 0.25, 0) -> 1.25 * 1 = 1.25.
  const auto e = combined_error({run_error(0.1, 0.4, 0), run_error(0.2, 0.1, 0)});
  EXPECT_NEAR(e[0], 1.5, 1e-14);  // as above: a few ulps
  EXPECT_NEAR(e[1], 1.25, 1e-14);
  EXPECT_TRUE(combined_error({}).empty());
}

// A file in the temp directory, unique per test and process, removed afterwards.
class CsvFile : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("ignis_compare_" + std::string(testing::UnitTest::GetInstance()
                                                 ->current_test_info()
                                                 ->name()) +
              "_" + std::to_string(::getpid()) + ".csv"))
                .string();
  }
  void TearDown() override { std::filesystem::remove(path_); }
  void write(const std::string& text) const { std::ofstream(path_) << text; }
  std::string path_;
};

TEST_F(CsvFile, RoundTrip) {
  const auto t = grid(0.001, 40);
  const auto src = table(t, {"0.02", "0.3", "0.7"},
                         {sample(t, ramp(0.01, 0.003, 7.3)), sample(t, ramp(0.02, 0.005, 5.1)),
                          sample(t, [](double x) { return 1.0 / 3.0 + x; })});
  {
    std::ofstream out(path_);
    out.precision(17);  // 17 significant digits round-trip any double
    out << "t_us";
    for (const auto& n : src.names) out << ",P_" << n << "mm";
    out << "\n";
    for (std::size_t k = 0; k < t.size(); ++k) {
      out << t[k];
      for (const auto& col : src.P) out << "," << col[k];
      out << "\n";
    }
  }
  const auto back = read_gauges_csv(path_);
  // from_chars is correctly rounded, so 17-digit text gives back the same bits: exact ==.
  EXPECT_EQ(back.names, src.names);
  EXPECT_EQ(back.t, src.t);
  EXPECT_EQ(back.P, src.P);
}

TEST_F(CsvFile, ErrorsNameFileAndLine) {
  write("time,P_0.02mm\n0,1\n");
  expect_error([&] { read_gauges_csv(path_); }, {path_ + ":1:", "t_us"});
  write("t_us,P_0.02\n0,1\n");
  expect_error([&] { read_gauges_csv(path_); }, {path_ + ":1:", "P_0.02"});
  write("t_us,P_0.02mm,P_0.3mm\n0,1,2\n0.1,1\n");
  expect_error([&] { read_gauges_csv(path_); }, {path_ + ":3:", "columns"});
  write("t_us,P_0.02mm\n0,1\n0.1,1.5x\n");
  expect_error([&] { read_gauges_csv(path_); }, {path_ + ":3:", "1.5x"});
  std::filesystem::remove(path_);
  expect_error([&] { read_gauges_csv(path_); }, {path_, "cannot open"});
}

}  // namespace
}  // namespace ignis::diagnostics

TEST(FilterPostShock, RemovesRingingAndKeepsTheFront) {
  using namespace ignis::diagnostics;
  // A step to 10 GPa at t = 0.1 us with ringing of amplitude 1 GPa and period 4 ns, sampled
  // every 0.1 ns. A 4 ns moving average over whole periods removes the sine exactly (to the
  // sampling of a period into 40 samples: a full period of samples sums to zero), and the
  // samples within half a window of the front are left as they were.
  GaugeTable t;
  t.names = {"g"};
  t.P.resize(1);
  for (int k = 0; k <= 3000; ++k) {
    const double time = k * 1e-4;
    t.t.push_back(time);
    t.P[0].push_back(time < 0.1 ? 0.0 : 10.0 + std::sin(2 * std::numbers::pi * (time - 0.1) / 0.004));
  }
  const GaugeTable f = filter_post_shock(t, 0.004 + 1e-9, 1.0);
  for (std::size_t k = 0; k < t.t.size(); ++k) {
    if (t.t[k] > 0.1 + 0.0021 && t.t[k] < 0.29) {
      EXPECT_NEAR(f.P[0][k], 10.0, 0.03) << t.t[k];
    }
    if (t.t[k] <= 0.102) {
      EXPECT_EQ(f.P[0][k], t.P[0][k]);
    }
  }
  EXPECT_NEAR(arrival_time(f.t, f.P[0], 5.0), arrival_time(t.t, t.P[0], 5.0), 1e-15);
}
