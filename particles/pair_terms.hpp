// The pair terms of the SPH equations (Eqs. 2.23-2.26, rates.hpp), each a pure function of
// one pair a-b: plain values in (r_ab = x_a - x_b, v_ab = v_a - v_b, the kernel's W_ab and
// F_ab with grad_a W_ab = F_ab r_ab, the pair means and the per-particle factors), the
// pair's contribution to particle a out. No ParticleSet, no material table: the loop in
// rates.hpp gathers the values and chooses, once per call, which optional terms it calls
// (SPH-EXA's *_kern.hpp shape). The artificial viscosity Pi_ab is `viscosity`
// (dissipation.hpp).
//
// Swapping a and b (r_ab -> -r_ab, v_ab -> -v_ab, the particle values swapped) negates the
// force-like terms exactly: each is a pair-symmetric factor (sums and means, exact in
// either order) times r_ab. The acceleration of a from b is m_b g_ab, so momentum is
// conserved to round-off (tests/pair_terms_test.cpp).
//
// Every expression keeps the order of operations of the loop it came from, so that the
// results are bitwise those of the single loop.
#pragma once
#include <algorithm>
#include <cmath>

#include "particles/dissipation.hpp"
#include "particles/kernel.hpp"
#include "particles/particle_set.hpp"

namespace ignis::sph::pair {

// The pressure part of g_ab (the acceleration of a from b is m_b g_ab), with the viscous
// pressure Pi_ab: -(P_a / rho_a^2 + P_b / rho_b^2 + Pi_ab) F r_ab. Across an uncoupled pair
// (two materials in contact, or a torn particle) there is contact, not cohesion: each
// pressure enters as max(P, 0).
template <int D>
Vec<D> pressure_force(double P_over_rho2_a, double P_over_rho2_b, double Pi_ab, double F,
                      const Vec<D>& rab, bool coupled) {
  const double pressure = coupled ? P_over_rho2_a + P_over_rho2_b
                                  : std::max(P_over_rho2_a, 0.0) + std::max(P_over_rho2_b, 0.0);
  return -(pressure + Pi_ab) * F * rab;
}

// The deviatoric part of g_ab: (S_a / rho_a^2 + S_b / rho_b^2) . r_ab F (coupled pairs only;
// contact transmits no shear).
template <int D>
Vec<D> strength_force(const Tensor<D>& S_over_rho2_a, const Tensor<D>& S_over_rho2_b, double F,
                      const Vec<D>& rab) {
  return F * ((S_over_rho2_a + S_over_rho2_b) * rab);
}

// The contact core's part of g_ab (sph_params.hpp, ContactCore): within r_core = radius s_ab,
// s_ab the mean rest spacing, 2 C^2 (1 - r / r_core)^2 / (s_ab (m_a + m_b) r) r_ab, C the mean
// rest sound speed, so that m_b g_ab is the force 2 mu C^2 / s_ab (1 - r / r_core)^2 over m_a;
// zero beyond.
// Whether a pair at distance `dist` is within the core (where the force is not zero).
inline bool in_contact_core(double dist, double radius, double spacing_a, double spacing_b) {
  return dist < radius * (0.5 * (spacing_a + spacing_b));
}

template <int D>
Vec<D> contact_core_force(const Vec<D>& rab, double dist, double radius, double spacing_a,
                          double spacing_b, double m_a, double m_b, double C_a, double C_b) {
  const double s_ab = 0.5 * (spacing_a + spacing_b);
  const double r_core = radius * s_ab;
  if (!(dist < r_core)) return Vec<D>::Zero();
  const double depth = 1.0 - dist / r_core;
  const double C = 0.5 * (C_a + C_b);
  return (2.0 * C * C * depth * depth / (s_ab * (m_a + m_b) * dist)) * rab;
}

// 1 / W(dx) h^D of the tensile correction's reference spacing dx = h / h_over_dx, once per
// evaluation.
template <int D>
double tensile_reference(double h_over_dx) {
  const double v_ref = 1.0 / h_over_dx;
  return 1.0 / ((2.0 - v_ref) * (2.0 - v_ref) * (2.0 - v_ref) * (2.0 - v_ref) *
                (1.0 + 2.0 * v_ref) * Wendland<D>::C);
}

// Monaghan's (2000) artificial-stress part of g_ab (one material): f^n (R_a + R_b) . r_ab F,
// f = W_ab / W(dx), R the per-particle artificial stress (strength.hpp, artificial_stress).
template <int D>
Vec<D> tensile_force(double W, double h_ab, double inv_W_ref, double exponent, double F,
                     const Tensor<D>& R_a, const Tensor<D>& R_b, const Vec<D>& rab) {
  const double f = W * Wendland<D>::h_pow_D(h_ab) * inv_W_ref;
  return (F * std::pow(f, exponent)) * ((R_a + R_b) * rab);
}

// The work part of de_a/dt of the pair force g_ab: -1/2 m_b v_ab . g_ab. Particle b gets
// -1/2 m_a v_ab . g_ab of the same pair (v_ba . g_ba = v_ab . g_ab): the pair's heating is
// split evenly per unit of the other's mass, and with m_a dv_a = -m_b dv_b = m_a m_b g_ab
// kinetic plus internal energy is conserved.
template <int D>
double work_rate(double m_b, const Vec<D>& vab, const Vec<D>& g) {
  return -(0.5 * m_b * vab.dot(g));
}

// The own split's shift of the pair vector (SphParams::own_work): g_a - g_b, the difference
// of the two particles' own parts of g_ab, so that -1/2 m_b (g_ab + shift) . u_ab is a's own
// pressure and stress work plus half the symmetric (viscous, core, tensile) work. Swapping a
// and b leaves it unchanged while g_ab changes sign: what it adds to a's share it takes from
// b's, and the pair's two shares still sum to its work.
template <int D>
Vec<D> own_pressure_shift(double P_over_rho2_a, double P_over_rho2_b, double F,
                          const Vec<D>& rab, bool coupled) {
  const double diff = coupled ? P_over_rho2_a - P_over_rho2_b
                              : std::max(P_over_rho2_a, 0.0) - std::max(P_over_rho2_b, 0.0);
  return -(diff * F) * rab;
}

template <int D>
Vec<D> own_strength_shift(const Tensor<D>& S_over_rho2_a, const Tensor<D>& S_over_rho2_b,
                          double F, const Vec<D>& rab) {
  return F * ((S_over_rho2_a - S_over_rho2_b) * rab);
}

// v_ab . r_ab of the two particles' velocities reconstructed at the pair's midpoint, as the
// viscosity sees it: v_a - phi/2 G_a r_ab and v_b + phi/2 G_b r_ab (G = dv_k/dx_l), phi van
// Leer's limiter of the projections r.G_a.r and r.G_b.r, with the whole jump back for a
// close approach (r_over_spacing < 1/2, dissipation.hpp). Swapping a and b gives the same
// value bit for bit (the limiter takes the two projections in a fixed order).
template <int D>
double reconstructed_approach(const Vec<D>& vab, const Vec<D>& rab, const Tensor<D>& G_a,
                              const Tensor<D>& G_b, double r_over_spacing) {
  const double ga = rab.dot(G_a * rab), gb = rab.dot(G_b * rab);
  const double phi = van_leer(std::min(ga, gb), std::max(ga, gb)) *
                     close_approach_factor(r_over_spacing);
  return (vab - (0.5 * phi) * ((G_a + G_b) * rab)).dot(rab);
}

// The pair's d(ln rho_a)/dt (Eq. 2.24 over rho): V_b v_ab . r_ab F, V_b = m_b / rho_b.
inline double density_rate(double volume_b, double vdotr, double F) {
  return volume_b * (vdotr * F);
}

// The pair's signal speed (Eq. 2.32): c_ab - 2 v_ab . r_ab / r, with the 2 (the report's
// beta at alpha = 1) raised to the pair's beta where that is larger: the quadratic viscosity
// beta rho mu^2 stiffens an approach as beta |v_ab . r_ab / r| does, and at beta = 4 the
// report's 2 let a 25 um flyer at 4.5 km/s (d/dx = 20, h = 2 dx) blow up at impact (c^2 < 0
// in its 12th step; fine at half the CFL number). c_ab is likewise raised to alpha_ab c_ab
// where alpha_ab > 1 (Phantom's alpha c + beta |v . r|): the linear viscosity is a diffusion
// whose explicit step needs alpha c dt / h below about 0.4 (measured: at the CFL number 0.3
// alpha = 1.25 is within 0.3 % of the step-converged gauges, 1.5 is 3 % off; at alpha = 2
// the CFL number 0.2 is converged and 0.25 is 3 % off; bench/RESULTS.md).
inline double signal_speed(double c_ab, double vdotr, double inv_dist, double beta_ab = 2.0,
                           double alpha_ab = 1.0) {
  return std::max(1.0, alpha_ab) * c_ab - std::max(2.0, beta_ab) * vdotr * inv_dist;
}

// The pair's artificial conduction into a (Eqs. 2.33-2.34, one material), with m_b / rho_ab
// (Price 2008) and the diffusive sign: m_b lambda_ab u_sig (e_a - e_b) r F / rho_ab, e the
// thermal energy. F < 0: heat flows from the hot particle to the cold one, and
// m_a de_a + m_b de_b = 0 for the pair.
inline double conduction_rate(double m_b, double lambda_ab, double P_a, double P_b,
                              double inv_rho_ab, double de_ab, double dist, double F) {
  return m_b * lambda_ab * conduction_signal(P_a, P_b, inv_rho_ab) * de_ab * dist * F *
         inv_rho_ab;
}

// The pair's part of the Laplacian of the thermal energy (Eq. 2.7), the conduction switch's
// source: 2 V_b (e_a - e_b) F.
inline double energy_laplacian(double volume_b, double de_ab, double F) {
  return volume_b * 2.0 * de_ab * F;
}

// The pair's XSPH correction of the velocity of a (Eq. 2.23, one material):
// -chi m_b W_ab / rho_ab v_ab.
template <int D>
Vec<D> xsph_velocity(double m_b, double chi, double W, double inv_rho_ab, const Vec<D>& vab) {
  return -(m_b * chi * W * inv_rho_ab) * vab;
}

// The pair's part of the velocity gradient L_kl = dv_k/dx_l at a (for dS/dt, one material):
// -V_b F v_ab r_ab^T. Swapping a and b leaves v_ab r_ab^T as it is.
template <int D>
Tensor<D> velocity_gradient(double volume_b, double F, const Vec<D>& vab, const Vec<D>& rab) {
  return -(volume_b * F) * (vab * rab.transpose());
}

}  // namespace ignis::sph::pair
