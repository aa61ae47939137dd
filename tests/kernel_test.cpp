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
