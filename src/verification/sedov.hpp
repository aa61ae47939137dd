// The Sedov-Taylor point-blast similarity solution: energy E released at t = 0 at the
// origin of a cold (P = 0), uniform gas of density rho0, for an ideal gas of index gamma.
// Closed-form profile of Kamm & Timmes, "On efficient generation of numerically robust
// Sedov solutions", LA-UR-07-2849 (standard case, uniform density: omega = 0).
#pragma once

namespace ignis::verification {

// geometry j: 1 planar, 2 cylindrical, 3 spherical. E is the energy of the whole blast in
// 3D (j = 3), per unit length (j = 2), and, following Kamm & Timmes, the energy on ONE
// side of the plane per unit area for j = 1: a symmetric slab x in (-R, R) holds 2 E.
//
// Accepted: 1 < gamma, gamma < 7 for j = 3 (7 is Kamm & Timmes' singular case, above it
// the vacuum case, both other closed forms), and |gamma - 2| >= 1e-6: at gamma = 2 their
// special value omega3 = j (2 - gamma) meets omega = 0, two exponents' denominators
// vanish and the closed form becomes a removable 0/0 that this code does not evaluate.
struct SedovProblem {
  int geometry;
  double gamma, rho0, E;
};

// alpha of E = alpha rho0 R^(j+2) / t^2, from the energy integral over the profile;
// xi0 = alpha^(-1/(j+2)). Kamm & Timmes tabulate it (0.8511 for gamma = 1.4, j = 3).
double sedov_alpha(const SedovProblem&);

// R = xi0 (E t^2 / rho0)^(1/(j+2)), t > 0.
double shock_radius(const SedovProblem&, double t);

struct SedovState {
  double rho, u, P;  // u: radial velocity, outward positive
};

// The state at distance r >= 0 from the centre (plane, axis) at time t > 0: the profile
// for r <= R (r = R gives the post-shock state), the ambient (rho0, 0, 0) for r > R.
// At r = 0 it returns the limit (rho = 0, u = 0, finite P); never NaN for valid input.
// Throws std::invalid_argument for a problem or (r, t) outside the ranges above.
SedovState sedov_state(const SedovProblem&, double r, double t);

}  // namespace ignis::verification
