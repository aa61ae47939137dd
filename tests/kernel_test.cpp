// The Wendland kernel (Eq. 2.2): normalisation by quadrature and gradient by finite
// differences in 1, 2 and 3 dimensions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "particles/kernel.hpp"

using namespace ignis::sph;

namespace {

// Integral of W over space with r^(D-1) weights: Simpson's rule on 2000 intervals. The
// integrand is a polynomial of degree <= 7 on [0, 2h], so Simpson's error is ~1e-13.
template <int D>
double integral(double h) {
  const int n = 2000;
  const double b = 2.0 * h, dr = b / n;
  const double shell = D == 1 ? 2.0 : D == 2 ? 2.0 * std::numbers::pi : 4.0 * std::numbers::pi;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double r = i * dr;
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    s += w * Wendland<D>::value(r, h) * std::pow(r, D - 1);
  }
  return shell * s * dr / 3.0;
}

template <int D>
void check_gradient(double h) {
  for (double v : {0.1, 0.5, 1.0, 1.5, 1.9}) {
    const double r = v * h, dr = 1e-6 * h;
    const double fd = (Wendland<D>::value(r + dr, h) - Wendland<D>::value(r - dr, h)) / (2 * dr);
    const double analytic = Wendland<D>::gradient_factor(r, h) * r;
    // Central differences: error ~ dr^2 W''' ~ 1e-12 relative, plus round-off ~1e-10/1e-6.
    EXPECT_NEAR(analytic, fd, 1e-7 * std::abs(fd) + 1e-9) << "D = " << D << ", v = " << v;
    // The pair loop takes W from value_and_gradient: the same W to round-off.
    EXPECT_NEAR(Wendland<D>::value_and_gradient(r, h).W, Wendland<D>::value(r, h),
                1e-14 * Wendland<D>::value(0.0, h));
  }
  EXPECT_EQ(Wendland<D>::value(2.0 * h, h), 0.0);
  EXPECT_EQ(Wendland<D>::gradient_factor(2.0 * h, h), 0.0);
}

}  // namespace

TEST(Kernel, NormalisedIn1D2D3D) {
  for (double h : {0.3, 1.0, 2.5}) {
    EXPECT_NEAR(integral<1>(h), 1.0, 1e-10);
    EXPECT_NEAR(integral<2>(h), 1.0, 1e-10);
    EXPECT_NEAR(integral<3>(h), 1.0, 1e-10);
  }
}

TEST(Kernel, GradientMatchesFiniteDifference) {
  check_gradient<1>(0.7);
  check_gradient<2>(0.7);
  check_gradient<3>(0.7);
}

TEST(Kernel, LatticeSumIsNearOneAtTheReportsSpacing) {
  // h = 1.5 dx in 1D: the discrete sum sum_b dx W(x_b) differs from the integral by the
  // aliasing of the kernel's Fourier transform at 2 pi / dx. Measured: +0.62 % on a
  // particle, -0.54 % half-way between two; the bound 0.7 % keeps that as a regression check.
  const double dx = 1.0, h = 1.5 * dx;
  for (double offset : {0.0, 0.25, 0.5}) {
    double s = 0;
    for (int b = -5; b <= 5; ++b) s += dx * Wendland<1>::value(std::abs(b * dx + offset), h);
    EXPECT_NEAR(s, 1.0, 7e-3) << "offset " << offset;
  }
}

// The 1D gradient's first moment on a lattice, by hand: at h = 2 dx the neighbours at 1, 2
// and 3 dx give -2 dx sum k^2 dx^2 F(k dx) = 255/256 (with F = -10 C (2 - v)^3 / h^3,
// C = 3/64), at 1.5 dx 80/81; against a direct sum of V_b (x_b - x_a) dW/dx_a over the
// lattice at several spacings, which it must equal to round-off.
TEST(Kernel, LatticeMomentIn1D) {
  EXPECT_NEAR(lattice_moment_1d(2.0), 255.0 / 256.0, 1e-15);
  EXPECT_NEAR(lattice_moment_1d(1.5), 80.0 / 81.0, 1e-15);
  for (double q : {1.0, 1.3, 1.75, 2.0, 2.6, 4.0}) {
    const double dx = 0.01, h = q * dx;
    double m = 0;
    for (int b = -20; b <= 20; ++b) {
      if (b == 0) continue;
      const double rab = -b * dx;  // x_a - x_b with a at 0
      m -= dx * rab * rab * Wendland<1>::gradient_factor(std::abs(rab), h);
    }
    EXPECT_NEAR(lattice_moment_1d(q), m, 1e-14) << "q = " << q;
  }
}
