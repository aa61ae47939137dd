// The Wendland kernel of Eq. 2.2, support 2h, in 1, 2 and 3 dimensions.
#pragma once
#include <numbers>

namespace ignis::sph {

template <int D>
struct Wendland {
  static_assert(D >= 1 && D <= 3);
  static constexpr double C = D == 1   ? 3.0 / 64.0
                              : D == 2 ? 7.0 / (64.0 * std::numbers::pi)
                                       : 21.0 / (256.0 * std::numbers::pi);
  static constexpr double support = 2.0;  // in units of h

  static double h_pow_D(double h) {
    if constexpr (D == 1) return h;
    else if constexpr (D == 2) return h * h;
    else return h * h * h;
  }

  // W(r, h).
  static double value(double r, double h) {
    const double v = r / h;
    if (v >= 2.0) return 0.0;
    const double t = 2.0 - v, t2 = t * t;
    return C / h_pow_D(h) * t2 * t2 * (1.0 + 2.0 * v);
  }

  // W and (dW/dr)/r of one pair, sharing the powers of 2 - v (the pair loop needs both);
  // d/dv [(2-v)^4 (1+2v)] = -10 v (2-v)^3.
  struct ValueAndGradient {
    double W, F;
  };
  static ValueAndGradient value_and_gradient(double r, double h) {
    const double inv_h = 1.0 / h;
    const double v = r * inv_h;
    if (v >= 2.0) return {0.0, 0.0};
    const double t = 2.0 - v, t3 = t * t * t;
    const double c = C / h_pow_D(h);
    return {c * t3 * t * (1.0 + 2.0 * v), -10.0 * c * t3 * inv_h * inv_h};
  }

  // (dW/dr)/r alone, so that grad_a W_ab = r_ab * gradient_factor: no square root needed.
  static double gradient_factor(double r, double h) { return value_and_gradient(r, h).F; }
};

// The first moment of the 1D kernel gradient on a uniform lattice of spacing dx = h / q,
// -sum_{b != a} dx (x_a - x_b)^2 F_ab: 1 in the continuum, 0.988 at q = 1.5 and 0.996 at 2
// (it oscillates towards 1 as q grows). The SPH gradient and divergence of a linear field on
// such a lattice are that fraction of the exact ones, so waves run at it times c.
inline double lattice_moment_1d(double q) {
  double m = 0;
  for (int k = 1; k < 2.0 * q; ++k) {
    const double r = k / q;  // in units of h, with h = 1
    m -= 2.0 * (1.0 / q) * r * r * Wendland<1>::gradient_factor(r, 1.0);
  }
  return m;
}

}  // namespace ignis::sph
