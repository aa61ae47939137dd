// Artificial viscosity (Eqs. 2.27-2.28) and conductivity (Eqs. 2.33-2.34) as pair terms, and
// the switches that evolve alpha and lambda per particle (Eqs. 2.29-2.32, 2.35-2.36).
#pragma once
#include <algorithm>
#include <cmath>

namespace ignis::sph {

struct DissipationParams {
  bool variable = true;        // VAD: alpha and lambda evolve; SAD: they stay as set
  double epsilon = 0.1;        // Eq. 2.28 and Eq. 2.36
  // variable mode (section 2.3.1 defaults; the report's A = A_u)
  double alpha_min = 0.0, alpha_max = 1.0, A = 5.0;
  double lambda_min = 0.0, lambda_max = 2.0, A_u = 5.0;
  int kappa = 1, kappa_u = 1;  // odd integers
  double decay_C = 0.1;        // Eq. 2.31
};

// Pi_ab of Eq. 2.27 with beta_ab = 2 alpha_ab; vdotr = v_ab . r_ab.
inline double viscosity(double alpha_ab, double c_ab, double inv_rho_ab, double h_ab,
                        double vdotr, double r2, double eps) {
  if (vdotr >= 0.0) return 0.0;
  const double mu = h_ab * vdotr / (r2 + eps * eps * h_ab * h_ab);
  return (2.0 * alpha_ab * mu - alpha_ab * c_ab) * mu * inv_rho_ab;
}

// u_sig of Eq. 2.34.
inline double conduction_signal(double P_a, double P_b, double inv_rho_ab) {
  return std::sqrt(std::abs(P_a - P_b) * inv_rho_ab);
}

inline double int_pow(double x, int k) {
  double r = 1.0;
  for (int i = 0; i < k; ++i) r *= x;
  return r;
}

// d(alpha)/dt of Eq. 2.29 (or d(lambda)/dt of Eq. 2.35 with its own bounds and source).
inline double switch_rate(double value, double vmin, double vmax, double amplitude, int kappa,
                          double source, double tau) {
  return -(value - vmin) / tau + amplitude * int_pow((vmax - value) / vmax, kappa) * source;
}

// S_u of Eq. 2.36. The report's sqrt(e + eps^2 c) mixes units; read as sqrt(|e| + eps^2 c^2)
// (e goes negative in products, so its magnitude is used).
inline double conduction_source(double h, double lap_e, double e, double c, double eps) {
  return h * std::abs(lap_e) / std::sqrt(std::abs(e) + eps * eps * c * c);
}

}  // namespace ignis::sph
