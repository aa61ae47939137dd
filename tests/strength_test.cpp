// Kapton strength (strength.hpp): the power-law fit through DuPont's three tensile points,
// the shear modulus, the capped flow curve, robustness of the fit and rejection of bad data.
//
// Hand values were computed independently of this code with /usr/bin/python3 and mpmath at
// 40 digits (mpmath.findroot on n, not bisection):
//   E = 2.5; pts = [(0.03, 0.069), (0.05, 0.090), (0.72, 0.231)]
//   ep = [e - s/E for e, s in pts]; r = (s2 - s1)/(s3 - s1)
//   n = findroot(lambda n: (ep2**n - ep1**n)/(ep3**n - ep1**n) - r, 0.4)
//   B = (s3 - s1)/(ep3**n - ep1**n); Y0 = s1 - B*ep1**n
// giving Y0 = 0.047284673779853724, B = 0.21966319780196384, n = 0.38361525925056187;
// the same on (log1p(e), s (1 + e)) gives the true-stress alternative quoted in
// docs/strength.md: Y0 = 0.064715332223707576, B = 0.63791247107193654,
// n = 0.67931147105821174.
#include "src/materials/strength.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace {

using namespace ignis::materials;

constexpr double kInf = std::numeric_limits<double>::infinity();

double rel_diff(double a, double b) { return std::abs(a - b) / std::abs(b); }

void expect_passes_through(const KaptonTensileData& d, const Hardening& h, const std::string& what) {
  for (int i = 0; i < 3; ++i) {
    const auto& p = d.points[i];
    const double ep = plastic_strain(p.strain, p.stress, d.E);
    EXPECT_NEAR(flow_stress(h, kInf, ep), p.stress, 1e-9) << what << " point " << i + 1;
  }
}

// Expects fit_hardening(d) to throw std::invalid_argument whose message contains `needle`.
void expect_rejected(const KaptonTensileData& d, const std::string& needle) {
  try {
    fit_hardening(d);
    ADD_FAILURE() << "no exception; expected one naming \"" << needle << "\"";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(KaptonTensileData, IsDuPontTable1) {
  const KaptonTensileData d;
  EXPECT_EQ(d.E, 2.5);
  EXPECT_EQ(d.nu, 0.34);
  EXPECT_EQ(d.points[0].strain, 0.03);
  EXPECT_EQ(d.points[0].stress, 0.069);
  EXPECT_EQ(d.points[1].strain, 0.05);
  EXPECT_EQ(d.points[1].stress, 0.090);
  EXPECT_EQ(d.points[2].strain, 0.72);
  EXPECT_EQ(d.points[2].stress, 0.231);
}

TEST(Hardening, FitPassesExactlyThroughThePoints) {
  const KaptonTensileData d;
  const Hardening h = fit_hardening(d);
  expect_passes_through(d, h, "DuPont data");
  // The third point is the ultimate, so the cap leaves it on the curve.
  const double ep3 = plastic_strain(d.points[2].strain, d.points[2].stress, d.E);
  EXPECT_NEAR(flow_stress(h, d.points[2].stress, ep3), d.points[2].stress, 1e-9);
}

TEST(Hardening, FitMatchesHandValues) {
  const Hardening h = fit_hardening(KaptonTensileData{});
  EXPECT_LT(rel_diff(h.Y0, 0.047284673779853724), 1e-12) << h.Y0;
  EXPECT_LT(rel_diff(h.B, 0.21966319780196384), 1e-12) << h.B;
  EXPECT_LT(rel_diff(h.n, 0.38361525925056187), 1e-12) << h.n;
  EXPECT_GT(h.Y0, 0.0);
  EXPECT_LT(h.Y0, 0.069);  // the "yield point at 3 %" is already past initial yield
}

TEST(Hardening, PlasticStrainOfThePoints) {
  const KaptonTensileData d;
  EXPECT_NEAR(plastic_strain(d.points[0].strain, d.points[0].stress, d.E), 0.0024, 1e-15);
  EXPECT_NEAR(plastic_strain(d.points[1].strain, d.points[1].stress, d.E), 0.0140, 1e-15);
  EXPECT_NEAR(plastic_strain(d.points[2].strain, d.points[2].stress, d.E), 0.6276, 1e-15);
}

// The alternative docs/strength.md weighs and rejects: the same fit on true stress and
// logarithmic strain, sigma (1 + eps) and ln(1 + eps).
TEST(Hardening, TrueStressAlternativeOfTheDocs) {
  KaptonTensileData t;
  for (auto& p : t.points) {
    p.stress *= 1.0 + p.strain;
    p.strain = std::log1p(p.strain);
  }
  const Hardening h = fit_hardening(t);
  expect_passes_through(t, h, "true-stress data");
  EXPECT_LT(rel_diff(h.Y0, 0.064715332223707576), 1e-12) << h.Y0;
  EXPECT_LT(rel_diff(h.B, 0.63791247107193654), 1e-12) << h.B;
  EXPECT_LT(rel_diff(h.n, 0.67931147105821174), 1e-12) << h.n;
  EXPECT_NEAR(t.points[2].stress, 0.39732, 1e-15);
}

TEST(ShearModulus, FromEAndNu) {
  EXPECT_NEAR(shear_modulus(2.5, 0.34), 2.5 / (2.0 * 1.34), 1e-15);
  EXPECT_NEAR(shear_modulus(2.5, 0.34), 0.93283582089552239, 1e-15);
  EXPECT_THROW(shear_modulus(0.0, 0.34), std::invalid_argument);
  EXPECT_THROW(shear_modulus(2.5, 0.5), std::invalid_argument);
  EXPECT_THROW(shear_modulus(2.5, -1.0), std::invalid_argument);
  EXPECT_THROW(shear_modulus(2.5, std::nan("")), std::invalid_argument);
}

TEST(KaptonStrength, CollectsFitModulusAndCap) {
  const KaptonStrength k = kapton_strength();
  const Hardening h = fit_hardening(KaptonTensileData{});
  EXPECT_NEAR(k.G, 2.5 / (2.0 * 1.34), 1e-15);
  EXPECT_EQ(k.Y_max, 0.231);
  EXPECT_EQ(k.hardening.Y0, h.Y0);
  EXPECT_EQ(k.hardening.B, h.B);
  EXPECT_EQ(k.hardening.n, h.n);
}

TEST(FlowStress, MonotonicAndCappedAtYmax) {
  const KaptonStrength k = kapton_strength();
  const double ep3 = 0.6276;
  double prev = flow_stress(k.hardening, k.Y_max, 0.0);
  EXPECT_EQ(prev, k.hardening.Y0);
  for (int i = 1; i <= 4000; ++i) {
    const double ep = 1e-3 * i;  // up to 4, far beyond the last point
    const double Y = flow_stress(k.hardening, k.Y_max, ep);
    EXPECT_LE(Y, k.Y_max) << ep;
    if (ep < ep3 * (1 - 1e-9)) {
      EXPECT_GT(Y, prev) << ep;
    } else {
      EXPECT_GE(Y, prev) << ep;
    }
    if (ep > ep3 * (1 + 1e-9)) {
      EXPECT_EQ(Y, k.Y_max) << ep;
    }
    prev = Y;
  }
  EXPECT_EQ(flow_stress(k.hardening, k.Y_max, 1e6), k.Y_max);
  // Without the cap the power law keeps rising past the ultimate.
  EXPECT_GT(flow_stress(k.hardening, kInf, 1.0), k.Y_max);
}

TEST(FlowStress, NegativeRoundOffIsZeroAndNanPropagates) {
  const KaptonStrength k = kapton_strength();
  EXPECT_EQ(flow_stress(k.hardening, k.Y_max, -1e-17), k.hardening.Y0);
  EXPECT_TRUE(std::isnan(flow_stress(k.hardening, k.Y_max, std::nan(""))));
}

// Perturbing each of the seven inputs (E and the three points) by up to 1 %: the fit still
// goes through the perturbed points and the flow curve moves by at most ~4 % where the data
// constrain it. Y0 alone moves by up to ~40 %: the first point's plastic strain,
// 0.03 - 0.069/2.5 = 0.0024, is a small difference of two nearly equal numbers, so the
// curve below it is poorly determined (docs/strength.md).
TEST(Hardening, RobustToSmallPerturbations) {
  const KaptonTensileData d0;
  const Hardening h0 = fit_hardening(d0);
  std::mt19937 rng(20211);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  for (int trial = 0; trial < 2000; ++trial) {
    KaptonTensileData d = d0;
    d.E *= 1 + u(rng);
    for (auto& p : d.points) {
      p.strain *= 1 + u(rng);
      p.stress *= 1 + u(rng);
    }
    const Hardening h = fit_hardening(d);
    expect_passes_through(d, h, "trial " + std::to_string(trial));
    EXPECT_GT(h.n, 0.0);
    EXPECT_LT(h.n, 1.0);
    EXPECT_GT(h.B, 0.0);
    EXPECT_LT(rel_diff(h.Y0, h0.Y0), 0.5) << trial;
    EXPECT_LT(rel_diff(h.B, h0.B), 0.1) << trial;
    EXPECT_LT(rel_diff(h.n, h0.n), 0.25) << trial;
    for (double ep : {0.005, 0.01, 0.05, 0.1, 0.3, 0.6}) {
      EXPECT_LT(rel_diff(flow_stress(h, kInf, ep), flow_stress(h0, kInf, ep)), 0.05) << trial << " " << ep;
    }
  }
  // Continuity: a 1e-8 change moves the parameters by a comparably small amount.
  KaptonTensileData d = d0;
  d.points[1].stress *= 1 + 1e-8;
  const Hardening h = fit_hardening(d);
  EXPECT_LT(rel_diff(h.Y0, h0.Y0), 1e-6);
  EXPECT_LT(rel_diff(h.B, h0.B), 1e-6);
  EXPECT_LT(rel_diff(h.n, h0.n), 1e-6);
}

TEST(Hardening, RejectsNonIncreasingStress) {
  KaptonTensileData d;
  d.points[1].stress = d.points[0].stress;  // 5 % point no higher than the 3 % point
  expect_rejected(d, "point 2");
  expect_rejected(d, "stress does not increase");

  d = KaptonTensileData{};
  d.points[2].stress = 0.085;
  expect_rejected(d, "point 3");
  expect_rejected(d, "stress does not increase");
}

TEST(Hardening, RejectsStrainAtOrBelowStressOverE) {
  KaptonTensileData d;
  d.points[0].strain = 0.02;  // below 0.069 / 2.5 = 0.0276
  expect_rejected(d, "point 1");
  expect_rejected(d, "strain is not above stress / E");

  d = KaptonTensileData{};
  d.points[1].strain = 0.036;  // exactly 0.090 / 2.5: no plastic strain
  expect_rejected(d, "point 2");

  d = KaptonTensileData{};
  d.E = 0.2;  // 0.231 / 0.2 > 0.72: every point elastic
  expect_rejected(d, "point 1");
}

TEST(Hardening, RejectsOtherUnfittableData) {
  KaptonTensileData d;
  d.points[1].strain = 0.038;  // plastic strain 0.002 < 0.0024: steeper than E from point 1
  expect_rejected(d, "point 2");
  expect_rejected(d, "plastic strain does not increase");

  d = KaptonTensileData{};
  d.points[1] = {0.2, 0.2};  // above the log-like curve through points 1 and 3: n <= 0
  expect_rejected(d, "point 2");
  expect_rejected(d, "n <= 0");

  d = KaptonTensileData{};
  d.points[0].stress = -0.01;
  expect_rejected(d, "point 1");

  d = KaptonTensileData{};
  d.points[2].strain = std::nan("");
  expect_rejected(d, "point 3");

  d = KaptonTensileData{};
  d.E = 0.0;
  expect_rejected(d, "tensile modulus");
}

}  // namespace
