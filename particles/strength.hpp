// Elastic-plastic strength: the deviatoric stress of Eqs. 2.12-2.15 with von Mises plasticity
// (radial return), and Monaghan's (2000) artificial stress against the tensile instability.
//
// The deviator is stored in-plane (D x D). In 1D (uniaxial strain) and 2D plane strain the
// out-of-plane strain rates vanish, so the out-of-plane deviator has no shear and its
// diagonal follows from the zero trace: S_zz = -(S_xx + S_yy) in 2D, S_yy = S_zz = -S_xx / 2
// in 1D. The Jaumann terms need no out-of-plane part since the spin is in-plane.
//
// The sign of the rotation terms: the report's Eq. 2.13 writes S Omega - Omega S with
// Omega_kl = (dv_k/dx_l - dv_l/dx_k)/2. A stress carried by a rigid rotation, S = R S0 R^T,
// obeys dS/dt = Omega S - S Omega (Omega is the spin, dR/dt = Omega R); the report's order
// would counter-rotate it. ignis uses the objective form (Libersky & Petschek 1991, whose
// S Omega^T + Omega S is the same); the rotation test checks it.
#pragma once
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "particles/particle_set.hpp"

namespace ignis::sph {

// A material's strength as the SPH needs it: the shear modulus and the flow stress, here the
// parametric hardening Y = min(Y0 + B eps_p^n, Y_max) (src/materials/strength.hpp fits it).
struct StrengthParams {
  double G = 0;  // GPa; 0: the material has no strength
  double Y0 = 0, B = 0, n = 1;
  double Y_max = std::numeric_limits<double>::infinity();
  bool active() const { return G > 0; }
  double flow_stress(double eps_p) const {
    return std::min(Y0 + (B > 0 ? B * std::pow(std::max(eps_p, 0.0), n) : 0.0), Y_max);
  }
};

// The second invariant J2 = S:S / 2 of the full three-dimensional deviator.
template <int D>
double second_invariant(const Tensor<D>& S) {
  const double in_plane = S.squaredNorm();
  if constexpr (D == 1) return 0.5 * (in_plane + 0.5 * in_plane);
  else if constexpr (D == 2) return 0.5 * (in_plane + S.trace() * S.trace());
  else return 0.5 * in_plane;
}

// dS/dt of Eq. 2.13 (objective Jaumann rate, see above) from the velocity gradient
// L_kl = dv_k/dx_l.
template <int D>
Tensor<D> deviatoric_rate(const Tensor<D>& L, const Tensor<D>& S, double G) {
  const Tensor<D> strain = 0.5 * (L + L.transpose());
  const Tensor<D> spin = 0.5 * (L - L.transpose());
  const double volumetric = strain.trace() / 3.0;  // out-of-plane strain rates are zero
  return 2.0 * G * (strain - volumetric * Tensor<D>::Identity()) + spin * S - S * spin;
}

// Von Mises: a deviator outside the yield surface sqrt(3 J2) = Y is scaled back onto it.
// Returns the equivalent plastic strain of the return, (sqrt(3 J2) - Y) / (3 G).
template <int D>
double radial_return(Tensor<D>& S, double Y, double G) {
  const double s_eq = std::sqrt(3.0 * second_invariant<D>(S));
  if (s_eq <= Y) return 0.0;
  S *= Y / s_eq;
  return (s_eq - Y) / (3.0 * G);
}

// Monaghan's artificial stress R_a for the Cauchy stress sigma = S - P I over rho^2: in the
// principal frame, -epsilon sigma_i / rho^2 for each tensile principal stress sigma_i > 0,
// zero otherwise (Gray, Monaghan & Swift 2001, epsilon about 0.3).
template <int D>
Tensor<D> artificial_stress(const Tensor<D>& sigma_over_rho2, double epsilon) {
  if constexpr (D == 1) {
    return Tensor<D>::Constant(sigma_over_rho2(0, 0) > 0 ? -epsilon * sigma_over_rho2(0, 0) : 0.0);
  } else {
    Eigen::SelfAdjointEigenSolver<Tensor<D>> eig(sigma_over_rho2);
    Vec<D> r = eig.eigenvalues();
    for (int k = 0; k < D; ++k) r[k] = r[k] > 0 ? -epsilon * r[k] : 0.0;
    return eig.eigenvectors() * r.asDiagonal() * eig.eigenvectors().transpose();
  }
}

}  // namespace ignis::sph
